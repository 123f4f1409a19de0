#pragma once
/// Umbrella header of hrom/collocation: Hermite–Simpson transcription with free
/// final time, exact sparse derivatives, solved by Ipopt.
#include "hrom/collocation/guess.hpp"
#include "hrom/collocation/heap.hpp"
#include "hrom/collocation/inputs.hpp"
#include "hrom/collocation/ipopt_registry.hpp"
#include "hrom/collocation/ipopt_solver.hpp"
#include "hrom/collocation/layout.hpp"
#include "hrom/collocation/nlp.hpp"
#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/collocation/problem.hpp"
#include "hrom/collocation/simulate.hpp"
#include "hrom/collocation/solution.hpp"
#include "hrom/collocation/solve.hpp"
#include "hrom/collocation/transcription.hpp"
