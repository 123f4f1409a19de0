#pragma once
/// \file
/// Non-template Ipopt front end for any NlpInterface: options pass-through, warm
/// start, timing, status. Implemented in src/solvers/ipopt/adapter.cpp.
///
/// Thread safety: Debian's MUMPS (dmumps_seq) keeps global state and is not
/// thread-safe, so every solve in the process holds one mutex (the "MUMPS lock")
/// for its whole duration; concurrent callers are serialized, never run in parallel.
#include <Eigen/Core>
#include <map>
#include <string>
#include <variant>

#include "hrom/solvers/ipopt/option.hpp"
#include "hrom/solvers/nlp.hpp"

namespace hrom::solvers {

class InteriorPoint;  // hrom/solvers/interior_point/solver.hpp

/// How a solve ended: Ipopt's return statuses (ApplicationReturnStatus), in hrom's
/// names so that hrom's headers do not need Ipopt's; status_name() gives Ipopt's name.
enum class SolveStatus {
  succeeded,                   ///< Solve_Succeeded
  acceptable,                  ///< Solved_To_Acceptable_Level
  infeasible,                  ///< Infeasible_Problem_Detected
  search_direction_too_small,  ///< Search_Direction_Becomes_Too_Small
  diverging,                   ///< Diverging_Iterates
  user_stop,                   ///< User_Requested_Stop (also SolveOptions::max_wall_seconds)
  feasible_point_found,        ///< Feasible_Point_Found
  max_iterations,              ///< Maximum_Iterations_Exceeded
  restoration_failed,          ///< Restoration_Failed
  step_computation_error,      ///< Error_In_Step_Computation
  max_cpu_time,                ///< Maximum_CpuTime_Exceeded
  too_few_degrees_of_freedom,  ///< Not_Enough_Degrees_Of_Freedom
  invalid_problem,             ///< Invalid_Problem_Definition
  invalid_option,              ///< Invalid_Option
  invalid_number,              ///< Invalid_Number_Detected
  unrecoverable_exception,     ///< Unrecoverable_Exception
  non_ipopt_exception,         ///< NonIpopt_Exception_Thrown
  insufficient_memory,         ///< Insufficient_Memory
  internal_error               ///< Internal_Error
};

/// Ipopt's name of a status ("Solve_Succeeded", "Maximum_Iterations_Exceeded", ...): what
/// Solution::status(), the summary and the solves CSV write.
std::string status_name(SolveStatus status);

/// Primal-dual point to start from (sizes n, n, n, m): typically a previous
/// Solution's. Enables Ipopt's warm_start_init_point.
struct WarmStart {
  /// The point y (n), its lower- and upper-bound multipliers (n each) and the
  /// constraint multipliers (m).
  ///@{
  Eigen::VectorXd x, z_lower, z_upper, lambda;
  ///@}
};

/// How solve() and solve_nlp() run Ipopt.
struct SolveOptions {
  /// The Hessian of the Lagrangian: exact (default), Gauss-Newton or Ipopt's L-BFGS.
  HessianMode hessian = HessianMode::exact;
  /// Threads for a transcription's per-point derivatives (Transcription::set_threads,
  /// >= 1; the values are the same bits for any count). collocation::solve() sets both
  /// on the transcription it solves.
  int threads = 1;
  /// Ipopt options, applied after hrom's defaults (so they override them). The
  /// defaults: print_level 0, sb yes, tol 1e-8, mumps_mem_percent 10 (measured in
  /// bench_collocation; see docs/collocation.md) and, when warm starting,
  /// warm_start_init_point yes with bound pushes 1e-9 and mu_init 1e-6.
  std::map<std::string, IpoptOption> ipopt;
  /// When set (non-empty x), start from this primal-dual point.
  WarmStart warm_start;
  /// Wall-clock limit of the solve [s], checked after every iteration (Ipopt 3.11's
  /// max_cpu_time counts CPU time over all threads); a solve that reaches it ends
  /// User_Requested_Stop with NlpResult::deadline_reached set. 0: none.
  double max_wall_seconds = 0.0;
  /// The collocation's solve() reports a solution as not accurate (Solution::accurate(),
  /// Solution::accuracy_warning()) when its worst interval error (state units, see
  /// interval_errors()) is above this; the NLP solve ignores it. 0 or less: no check.
  double max_interval_error = 1e-3;
  /// When set, solve_nlp() runs this interior-point solver instead of Ipopt
  /// (hrom/solvers/interior_point/solver.hpp): it keeps its KKT factorization's symbolic
  /// analysis from one solve of the same structure to the next, and takes no MUMPS lock.
  /// Not owned; the caller keeps it alive and uses it from one thread at a time.
  InteriorPoint* interior_point = nullptr;
};

/// What an NLP solve returns: the point, its multipliers and bookkeeping.
struct NlpResult {
  Eigen::VectorXd x;        ///< n
  Eigen::VectorXd z_lower;  ///< n, bound multipliers
  Eigen::VectorXd z_upper;  ///< n
  Eigen::VectorXd lambda;   ///< m, constraint multipliers
  /// f(y) at the returned point.
  double objective = 0.0;
  /// How Ipopt's solve ended.
  SolveStatus status = SolveStatus::internal_error;
  std::string status_name;  ///< e.g. "Solve_Succeeded"
  /// Ipopt iterations.
  int iterations = 0;
  double function_seconds = 0.0;    ///< in f and c evaluations
  double derivative_seconds = 0.0;  ///< in gradient, Jacobian and Hessian evaluations
  double total_seconds = 0.0;       ///< wall time of the solve (lock wait excluded)
  /// The solve was stopped by SolveOptions::max_wall_seconds.
  bool deadline_reached = false;
  /// Time in Ipopt itself (the linear solves and the rest) [s].
  double solver_seconds() const { return total_seconds - function_seconds - derivative_seconds; }
  /// Solve_Succeeded or Solved_To_Acceptable_Level.
  bool success() const {
    return status == SolveStatus::succeeded || status == SolveStatus::acceptable;
  }
};

/// Solve nlp with Ipopt (thread-safe by the MUMPS lock; see above), or with
/// options.interior_point when it is set.
/// Throws std::invalid_argument when a warm start has the wrong sizes.
NlpResult solve_nlp(NlpInterface& nlp, const SolveOptions& options = {});

}  // namespace hrom::solvers
