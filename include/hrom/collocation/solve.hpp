#pragma once
/// Solve a transcribed problem with Ipopt and unpack the result into a Solution.
#include <Eigen/Core>

#include "hrom/collocation/guess.hpp"
#include "hrom/solvers/ipopt/solver.hpp"
#include "hrom/collocation/solution.hpp"
#include "hrom/collocation/transcription.hpp"

namespace hrom::collocation {

// The options a solve takes and the Ipopt front end it runs (solvers/ipopt/).
using solvers::IpoptOption;
using solvers::IpoptOptions;
using solvers::SolveOptions;
using solvers::solve_nlp;

/// Solution from an NLP result of transcription (evaluates f at the knots once).
template <class P>
Solution unpack_solution(Transcription<P>& transcription, NlpResult result) {
  const Layout& L = transcription.layout();
  Solution s;
  const Eigen::VectorXd& y = result.x;
  s.final_time = y(L.tf_index());
  s.times = knot_times(transcription.problem(), s.final_time);
  s.states.resize(L.nx, L.N + 1);
  s.controls.resize(L.nu, L.N + 1);
  s.state_derivatives.resize(L.nx, L.N + 1);
  s.cost = transcription.objective(y);  // also refreshes the knot values at y
  for (int j = 0; j <= L.N; ++j) {
    s.states.col(j) = y.segment(L.state_index(j), L.nx);
    s.controls.col(j) = y.segment(L.control_index(j), L.nu);
    s.state_derivatives.col(j) = transcription.knot_derivative(j);
  }
  s.defect_multipliers =
      Eigen::Map<const Eigen::MatrixXd>(result.lambda.data(), L.nx, L.N);
  s.nlp = std::move(result);
  return s;
}

/// Solve an existing transcription from its start point (or options.warm_start), with
/// options.hessian as its Hessian model and options.threads for its derivatives (both
/// set on the transcription). Keep the transcription alive to re-solve (MPC): its
/// patterns are built once.
/// The solution's worst interval error (Solution::max_interval_error, accurate()) is
/// measured when options.max_interval_error > 0: eight evaluations of the dynamics per
/// interval.
template <class P>
Solution solve(Transcription<P>& transcription, const SolveOptions& options = {}) {
  transcription.set_hessian_model(options.hessian);
  transcription.set_threads(options.threads);
  NlpResult result = solve_nlp(transcription, options);
  Solution s = unpack_solution(transcription, std::move(result));
  s.interval_error_limit = options.max_interval_error;
  if (options.max_interval_error > 0.0 && s.num_intervals() > 0) {
    const Eigen::MatrixXd err = interval_errors(transcription.problem(), s);
    Eigen::Index state = 0, interval = 0;
    s.max_interval_error = err.maxCoeff(&state, &interval);
    s.worst_state = static_cast<int>(state);
    s.worst_interval = static_cast<int>(interval);
  }
  return s;
}

/// One-shot: transcribe problem, start from guess, solve.
template <class P>
Solution solve(const P& problem, const Guess& guess, const SolveOptions& options = {}) {
  Transcription<P> transcription(problem);
  transcription.set_guess(guess);
  return solve(transcription, options);
}

}  // namespace hrom::collocation
