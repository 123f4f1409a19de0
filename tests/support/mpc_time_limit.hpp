#pragma once
/// \file
/// The config override tests use to lift the MPC's per-solve CPU-time limit.
#include <string>

namespace hrom::test {

/// `mpc.max_solve_time` (Ipopt's max_cpu_time per solve) far above any solve: on a slow
/// machine or under the sanitizers the default limit turns solves into PD fallbacks,
/// which keep no plan and change the walk a test compares or measures. `mpc.deadline`
/// is a separate wall-clock limit and stays as configured.
inline const std::string kNoMpcTimeLimit = "mpc.max_solve_time=600";

/// The same as a `hrom-walk` argument, with a leading space.
inline const std::string kNoMpcTimeLimitArg = " --set " + kNoMpcTimeLimit;

}  // namespace hrom::test
