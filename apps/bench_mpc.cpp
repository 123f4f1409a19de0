/// hrom-bench-mpc: the receding-horizon thrust controller's solve-time distribution
/// over the default walk, and in the same run the same receding problem solved from
/// states of a PD walk with the exact (AD) Jacobian and with a dense central-difference
/// Jacobian and gradient, so the ratio of the two solve times is measured on the
/// problem the controller actually solves. Times are medians (the machine is shared).
/// The walk runs twice, first with the C library's default allocator settings and then
/// with freed memory retained (solvers/ipopt/heap.hpp), as hrom-walk runs it. With
/// --solvers, the walk is also run in turn on Ipopt with a new application per solve, on
/// Ipopt with one application kept across the solves (ReOptimizeTNLP) and on the interior
/// point, and their distributions, deadline misses and attitude errors (against PD's)
/// are compared.
#include <CLI/CLI.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include "hrom/solvers/ipopt/heap.hpp"
#include "solvers/interior_point/supernodal_ldlt.hpp"  // the interior point's private factorization (src/)
#include "hrom/control/optimal_thrust.hpp"
#include "hrom/control/pd_thrust.hpp"
#include "hrom/control/thrust_ocp.hpp"
#include "hrom/control/whole_body_ocp.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/sim/walk.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Nearest-rank percentile (as hrom::solve_time_stats computes p95).
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(n)));
  return v[std::min(n - 1, rank == 0 ? 0 : rank - 1)];
}

/// "name xcount, ..." of the statuses.
std::string status_counts(const std::vector<std::string>& statuses) {
  std::map<std::string, int> counts;
  for (const std::string& s : statuses) ++counts[s];
  std::string out;
  for (const auto& [name, count] : counts) {
    if (!out.empty()) out += ", ";
    out += name + " x" + std::to_string(count);
  }
  return out;
}

/// Minor page faults of the process so far.
long page_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

struct MpcWalk {
  hrom::WalkResult result;
  std::vector<hrom::SolveRecord> solves;
  long page_faults = 0;  ///< minor page faults during the walk
  long factorizations = 0;  ///< the interior point's KKT factorizations (0 on Ipopt)
};

/// The MPC walk of cfg; `reoptimize`: on Ipopt, one application kept across the solves
/// (ThrustOcp::set_ipopt_reoptimize).
MpcWalk mpc_walk(const hrom::Config& cfg, bool reoptimize = false) {
  MpcWalk w;
  hrom::MpcThrust mpc = hrom::make_mpc_thrust(cfg);
  mpc.ocp().set_ipopt_reoptimize(reoptimize);
  const long before = page_faults();
  w.result = hrom::run_walk(cfg, mpc);
  w.page_faults = page_faults() - before;
  w.solves = mpc.solves();
  if (const hrom::solvers::InteriorPoint* ipm = mpc.ocp().interior_point()) w.factorizations = ipm->factorizations();
  return w;
}

/// The walk with one more thread spinning beside it the whole time: one core busy.
MpcWalk mpc_walk_loaded(const hrom::Config& cfg) {
  std::atomic<bool> stop{false};
  std::thread busy([&] {
    volatile double sink = 0.0;
    while (!stop.load(std::memory_order_relaxed))
      for (int i = 0; i < 100000; ++i) sink = sink + 1e-9 * i;
  });
  MpcWalk w = mpc_walk(cfg);
  stop = true;
  busy.join();
  return w;
}

/// A solve's wall time with the prediction before it, as the summary's solve_ms_* [ms].
double step_ms(const hrom::SolveRecord& s) { return s.wall_ms + s.predict_ms; }

int deadline_misses(const std::vector<hrom::SolveRecord>& solves) {
  return static_cast<int>(std::count_if(solves.begin(), solves.end(), [](const auto& s) { return s.late; }));
}

struct FdRow {
  double t = 0.0;
  int exact_iterations = 0, fd_iterations = 0;
  double exact_ms = 0.0, fd_ms = 0.0;
  std::string exact_status, fd_status;
};

}  // namespace

/// The interior point's KKT factorization on the receding problem: its matrix
/// [H + I, J^T; J, -1e-8 I] (the Gauss-Newton Hessian H and Jacobian J given as values
/// of tr's patterns), fixed variables left out as the solver leaves them, in
/// AMD order; factorized 500 times by the solver's SupernodalLdlt and by Eigen's
/// SimplicialLDLT, interleaved: medians, the median of the per-pair ratio, and the
/// largest relative difference of the pivots.
template <class Tr>
void kkt_factorizations(const Tr& tr, const Eigen::VectorXd& jac, const Eigen::VectorXd& hess) {
  const int n = tr.num_variables(), m = tr.num_constraints(), dim = n + m;
  Eigen::VectorXd yl(n), yu(n), cl(m), cu(m);
  tr.bounds(yl, yu, cl, cu);
  hrom::solvers::IndexVec jr, jc, hr, hc;
  tr.jacobian_structure(jr, jc);
  tr.hessian_structure(hr, hc);
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index k = 0; k < hr.size(); ++k)
    if (yl(hr(k)) != yu(hr(k)) && yl(hc(k)) != yu(hc(k)))
      t.emplace_back(std::max(hr(k), hc(k)), std::min(hr(k), hc(k)), hess(k));
  for (Eigen::Index k = 0; k < jr.size(); ++k)
    if (yl(jc(k)) != yu(jc(k))) t.emplace_back(n + jr(k), jc(k), jac(k));
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
  for (int i = 0; i < m; ++i) t.emplace_back(n + i, n + i, -1e-8);
  Eigen::SparseMatrix<double> lower(dim, dim);
  lower.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(full, inverse);
  const Eigen::VectorXi perm = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>(inverse.inverse()).indices();
  std::vector<Eigen::Triplet<double>> tp;
  for (const auto& e : t) {
    const int r = perm(e.row()), c = perm(e.col());
    tp.emplace_back(std::min(r, c), std::max(r, c), e.value());
  }
  Eigen::SparseMatrix<double> K(dim, dim);
  K.setFromTriplets(tp.begin(), tp.end());
  K.makeCompressed();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> eigen;
  eigen.analyzePattern(K);
  hrom::solvers::SupernodalLdlt own;
  own.analyze(K);
  std::vector<double> own_us, eigen_us, ratio;
  bool ok = true;
  for (int rep = 0; rep < 500; ++rep) {
    const auto t0 = Clock::now();
    ok = own.factorize(K) && ok;
    const auto t1 = Clock::now();
    eigen.factorize(K);
    const auto t2 = Clock::now();
    own_us.push_back(1e6 * std::chrono::duration<double>(t1 - t0).count());
    eigen_us.push_back(1e6 * std::chrono::duration<double>(t2 - t1).count());
    ratio.push_back(own_us.back() / eigen_us.back());
  }
  const Eigen::VectorXd& d = eigen.vectorD();
  const double pivot_diff =
      ok && eigen.info() == Eigen::Success ? ((own.pivots() - d).array().abs() / d.array().abs()).maxCoeff() : NAN;
  std::printf("\nThe interior point's KKT factorization on this problem (dimension %d, nnz(L) %ld, %d supernodes),\n"
              "medians of 500, interleaved:\n\n%-46s %12s %12s %8s\n",
              dim, static_cast<long>(eigen.matrixL().nestedExpression().nonZeros()), own.supernodes(), "",
              "own [us]", "Eigen [us]", "own/Eigen");
  std::printf("%-46s %12.1f %12.1f %8.3f\n", "LDL^T: SupernodalLdlt / SimplicialLDLT", median(own_us),
              median(eigen_us), median(ratio));
  std::printf("%-46s %12.1e\n", "largest relative difference of the pivots", pivot_diff);
}

/// One receding problem's derivatives at the walk's start state, perturbed, with the
/// model's own first derivatives (JacobianMode::automatic) and with forward AD of every
/// functor (JacobianMode::forward_ad): medians of 200 evaluations each, interleaved, on
/// one thread, and their ratio.
void derivative_modes(const hrom::Config& cfg) {
  auto ocp = hrom::ThrustOcp::receding(hrom::planned_walk(cfg), hrom::receding_problem_options(cfg.ocp, cfg.mpc),
                                       cfg.mpc.horizon, cfg.mpc.intervals);
  auto& tr = ocp->transcription();
  tr.set_threads(1);
  tr.set_hessian_model(hrom::collocation::HessianMode::gauss_newton);
  const int N = cfg.mpc.intervals;
  const hrom::ThrustOcpState x0 = hrom::ocp_state(hrom::initial_state(cfg));
  ocp->set_start_state(0.5, x0);
  hrom::collocation::Guess guess;
  guess.states = x0.replicate(1, N + 1);
  guess.controls = Eigen::MatrixXd::Zero(4, N + 1);
  guess.controls.row(0).setConstant(0.25 * cfg.model.mass * 9.81);
  guess.final_time = cfg.mpc.horizon;
  tr.set_guess(guess);
  Eigen::VectorXd y = tr.start_point();
  Eigen::VectorXd grad(tr.num_variables()), jac(tr.jacobian_nonzeros()), hess(tr.hessian_nonzeros());
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(tr.num_constraints());
  using hrom::collocation::JacobianMode;
  const JacobianMode modes[2] = {JacobianMode::automatic, JacobianMode::forward_ad};
  std::vector<double> first[2], gn[2];
  for (int rep = 0; rep < 200; ++rep)
    for (int m = 0; m < 2; ++m) {
      tr.set_jacobian_mode(modes[m]);
      y(0) += 1e-9;  // a new point: nothing cached
      auto t0 = Clock::now();
      tr.objective_gradient(y, grad);
      tr.jacobian_values(y, jac);
      auto t1 = Clock::now();
      tr.hessian_values(y, 1.0, lambda, hess);
      auto t2 = Clock::now();
      first[m].push_back(1e6 * std::chrono::duration<double>(t1 - t0).count());
      gn[m].push_back(1e6 * std::chrono::duration<double>(t2 - t1).count());
    }
  std::printf("\nOne receding problem's derivatives (%d intervals, one thread), medians of 200:\n\n"
              "%-46s %12s %12s %8s\n",
              N, "", "own [us]", "AD [us]", "own/AD");
  std::printf("%-46s %12.1f %12.1f %8.3f\n", "gradient + Jacobian (values included)", median(first[0]),
              median(first[1]), median(first[0]) / median(first[1]));
  std::printf("%-46s %12.1f %12.1f %8.3f\n", "Gauss-Newton Hessian (first order cached)", median(gn[0]),
              median(gn[1]), median(gn[0]) / median(gn[1]));
  kkt_factorizations(tr, jac, hess);
}

/// The default MPC walk on cfg: its solve-time distribution and what it walked, beside
/// PD's walk on the same config, and the same walk with the C library's default allocator.
/// Returns the walk with freed memory retained (as hrom-walk runs it).
MpcWalk walk_tables(const hrom::Config& cfg) {
  // ---- the MPC walk, first with the C library's default allocator settings, then
  // with freed memory retained (as hrom-walk runs it) ----
  const MpcWalk plain = mpc_walk(cfg);
  const bool retained = hrom::solvers::retain_freed_memory();
  const MpcWalk walk = mpc_walk(cfg);
  const hrom::WalkResult& r = walk.result;
  const std::vector<hrom::SolveRecord>& solves = walk.solves;
  std::vector<double> ms, ms_warm, iterations, function_ms, derivative_ms, predict_ms;
  int successes = 0, under_period = 0;
  const double period_ms = 1e3 * cfg.mpc.period;
  for (std::size_t i = 0; i < solves.size(); ++i) {
    const hrom::SolveRecord& s = solves[i];
    ms.push_back(step_ms(s));
    if (i > 0) ms_warm.push_back(step_ms(s));
    if (i > 0) predict_ms.push_back(s.predict_ms);
    iterations.push_back(s.iterations);
    function_ms.push_back(s.function_ms);
    derivative_ms.push_back(s.derivative_ms);
    if (s.success) ++successes;
    if (step_ms(s) < period_ms) ++under_period;
  }
  // The PD walk on the same config: the reference for the MPC's attitude error and peak force.
  hrom::PdThrust pd_thrust(cfg.model, cfg.pd);
  const hrom::WalkResult pd_walk = hrom::run_walk(cfg, pd_thrust);
  const double n_solves = static_cast<double>(std::max<std::size_t>(1, solves.size()));

  std::printf("MPC thrust controller over the default walk (%s):\n"
              "horizon %.3f s, %d intervals, period %.3f s, max %d iterations, tol %g, latency %s, deadline %g s;\n"
              "walk %.2f s simulated%s, realtime factor %.3f%s.\n\n",
              hrom::default_config_path().c_str(), cfg.mpc.horizon, cfg.mpc.intervals,
              cfg.mpc.period, cfg.mpc.max_iterations, cfg.mpc.tolerance, hrom::config_value_text(cfg, "mpc.latency").c_str(),
              cfg.mpc.deadline, r.duration_s,
              r.fell ? (std::string(" (fell: ") + r.fall_message + ")").c_str() : "",
              r.realtime_factor, retained ? ", freed memory retained" : ", default allocator (retaining not supported here)");
  std::printf("%-40s %12s\n", "quantity", "value");
  std::printf("%-40s %12zu\n", "solves", solves.size());
  std::printf("%-40s %12d\n", "successes", successes);
  std::printf("%-40s %12.1f\n", "iterations median", median(iterations));
  if (walk.factorizations > 0) {
    double total = 0.0;
    for (double it : iterations) total += it;
    std::printf("%-40s %12.2f\n", "KKT factorizations per iteration", static_cast<double>(walk.factorizations) / total);
  }
  std::printf("%-40s %12.3f\n", "solve time median [ms]", median(ms));
  std::printf("%-40s %12.3f\n", "solve time median w/o first solve [ms]", median(ms_warm));
  std::printf("%-40s %12.3f\n", "solve time p90 [ms]", percentile(ms, 0.90));
  std::printf("%-40s %12.3f\n", "solve time p95 [ms]", percentile(ms, 0.95));
  std::printf("%-40s %12.3f\n", "solve time p99 [ms]", percentile(ms, 0.99));
  std::printf("%-40s %12.3f\n", "solve time max [ms]",
              ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()));
  std::printf("%-40s %12.3f\n", "solve time min [ms]",
              ms.empty() ? 0.0 : *std::min_element(ms.begin(), ms.end()));
  std::printf("%-40s %12.3f\n", "first (cold) solve [ms]", ms.empty() ? 0.0 : ms.front());
  std::printf("%-40s %12.3f\n", "of a solve: values median [ms]", median(function_ms));
  std::printf("%-40s %12.3f\n", "of a solve: derivatives median [ms]", median(derivative_ms));
  std::printf("%-40s %12.3f\n", "before a solve: prediction median [ms]", median(predict_ms));
  std::printf("%-40s %12.3f\n", "fraction of solves under the period",
              under_period / n_solves);
  std::printf("%-40s %12d\n", "deadline misses (mpc.deadline)", deadline_misses(solves));
  std::printf("%-40s %12.3f\n", "walk realtime factor", r.realtime_factor);
  std::printf("%-40s %12.4f\n", "RMS attitude error [deg]", r.rms_attitude_error_deg);
  std::printf("%-40s %12.4f\n", "  PD's on the same walk [deg]", pd_walk.rms_attitude_error_deg);
  std::printf("%-40s %12.3f\n", "  MPC / PD", r.rms_attitude_error_deg / pd_walk.rms_attitude_error_deg);
  std::printf("%-40s %12.3f\n", "peak EDF force [N]", r.thrust_max_N);
  std::printf("%-40s %12.3f\n", "  PD's [N]", pd_walk.thrust_max_N);
  std::printf("\nmedian solve vs period: %.3f ms of %.3f ms\n", median(ms), period_ms);
  std::printf("solve statuses: %s\n", status_counts([&] {
                std::vector<std::string> s;
                for (const hrom::SolveRecord& rec : solves) s.push_back(rec.status);
                return s;
              }()).c_str());

  std::printf("\nThe same walk twice in this run, the default allocator first:\n\n"
              "%-24s %12s %12s %12s %14s %12s\n",
              "allocator", "median [ms]", "p95 [ms]", "sum [ms]", "page faults", "realtime");
  for (const MpcWalk* w : {&plain, &walk}) {
    std::vector<double> v;
    double sum = 0.0;
    for (const hrom::SolveRecord& s : w->solves) {
      v.push_back(step_ms(s));
      sum += step_ms(s);
    }
    std::printf("%-24s %12.3f %12.3f %12.1f %14ld %12.3f\n",
                w == &plain ? "default" : (retained ? "freed memory retained" : "default (again)"), median(v),
                percentile(v, 0.95), sum, w->page_faults, w->result.realtime_factor);
  }

  return walk;
}

/// The walk of `walk` again with one core kept busy beside it, and the two compared.
void loaded_table(const hrom::Config& cfg, const MpcWalk& walk) {
  const MpcWalk busy = mpc_walk_loaded(cfg);
  std::printf("\nThe same walk with one core kept busy beside it (freed memory retained in both):\n\n"
              "%-16s %12s %12s %12s %12s %10s %10s %10s\n",
              "machine", "median [ms]", "p95 [ms]", "p99 [ms]", "max [ms]", "misses", "fell", "realtime");
  for (const MpcWalk* w : {&walk, &busy}) {
    std::vector<double> v;
    for (const hrom::SolveRecord& s : w->solves) v.push_back(step_ms(s));
    std::printf("%-16s %12.3f %12.3f %12.3f %12.3f %10d %10s %10.3f\n", w == &walk ? "quiet" : "one core busy",
                median(v), percentile(v, 0.95), percentile(v, 0.99),
                v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()), deadline_misses(w->solves),
                w->result.fell ? "yes" : "no", w->result.realtime_factor);
  }
}

/// The whole-body plan (ocp.legs = free, the config's objective) of the walk, solved by
/// its continuation: the problem's size, then per step its iterations and wall time split
/// into derivatives (gradient, Jacobian, Hessian), function evaluations and the solver
/// (Ipopt with MUMPS). Returns false when a step did not converge (its rows are printed).
bool whole_body_table(const hrom::Config& cfg) {
  hrom::Config c = cfg;
  c.ocp.legs = hrom::OcpLegs::free;
  std::vector<hrom::WholeBodyStep> steps;
  std::string failure;
  std::unique_ptr<hrom::WholeBodyOcp> ocp;
  try {
    ocp = hrom::solve_whole_body_plan(hrom::planned_walk(c), c.ocp, hrom::pd_rollout(c, c.pd), steps);
  } catch (const hrom::PlanNotConverged& e) {
    failure = e.what();
    ocp = std::make_unique<hrom::WholeBodyOcp>(hrom::planned_walk(c), c.ocp);  // the problem, for its size
  }
  const auto& t = ocp->transcription();
  std::printf("\nThe whole-body plan (ocp.legs = free, %s, %d intervals: n = %d, m = %d, %d Jacobian + %d Hessian "
              "nonzeros),\nits continuation's solves (the first is the scripted-legs plan, a smaller problem):\n",
              hrom::to_string(c.ocp.objective), c.ocp.intervals, t.num_variables(), t.num_constraints(),
              t.jacobian_nonzeros(), t.hessian_nonzeros());
  std::printf("%-44s %-26s %6s %9s %12s %10s %10s %9s\n", "step", "status", "iter", "wall [s]", "derivs [s]",
              "funcs [s]", "solver [s]", "ms/iter");
  double wall = 0.0, derivs = 0.0, solver = 0.0;
  long iterations = 0;
  for (const hrom::WholeBodyStep& k : steps) {
    const hrom::solvers::NlpResult& r = k.solution.nlp;
    std::printf("%-44.44s %-26s %6d %9.2f %12.2f %10.2f %10.2f %9.1f\n", k.name.c_str(), r.status_name.c_str(),
                r.iterations, r.total_seconds, r.derivative_seconds, r.function_seconds, r.solver_seconds(),
                1e3 * r.total_seconds / std::max(1, r.iterations));
    wall += r.total_seconds;
    derivs += r.derivative_seconds;
    solver += r.solver_seconds();
    iterations += r.iterations;
  }
  std::printf("%-44s %-26s %6ld %9.2f %12.2f %10s %10.2f   (derivatives %.0f %%, solver %.0f %%)\n", "all",
              failure.empty() ? "converged" : "did not converge", iterations, wall, derivs, "", solver,
              100.0 * derivs / std::max(1e-12, wall), 100.0 * solver / std::max(1e-12, wall));
  if (!failure.empty()) std::printf("%s\n", failure.c_str());
  return failure.empty();
}

/// The walk on each NLP solver (mpc.solver) in turn, `rounds` times, medians over them.
void solver_table(const hrom::Config& cfg, int rounds) {
  // Each solver walks in turn, `rounds` times, so that a change of load hits both alike.
  hrom::PdThrust pd(cfg.model, cfg.pd);
  const double pd_rms = hrom::run_walk(cfg, pd).rms_attitude_error_deg;
  struct SolverRow {
    std::vector<double> median_ms, p95_ms, p99_ms, max_ms, realtime;
    std::vector<int> misses, failures;
    hrom::WalkResult walk;
    long iterations = 0;
    std::size_t solves = 0;
    std::vector<std::string> statuses;  // of the last round's solves
  };
  // Ipopt with a new application per solve (what mpc.solver = ipopt does), Ipopt with one
  // kept across the solves (ReOptimizeTNLP), and the interior point: how much of the
  // interior point's gain is Ipopt's per-solve set-up, how much the solver.
  const std::vector<hrom::OcpSolver> kinds = {hrom::OcpSolver::ipopt, hrom::OcpSolver::ipopt,
                                              hrom::OcpSolver::interior_point};
  const std::vector<const char*> names = {"ipopt", "ipopt_reoptimize", "interior_point"};
  std::vector<SolverRow> rows(kinds.size());
  for (int round = 0; round < rounds; ++round)
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      hrom::Config c = cfg;
      c.mpc.solver = kinds[k];
      const MpcWalk w = mpc_walk(c, k == 1);
      std::vector<double> v;
      int failures = 0;
      long iterations = 0;
      for (const hrom::SolveRecord& s : w.solves) {
        v.push_back(step_ms(s));
        failures += !s.success && !s.late;
        iterations += s.iterations;
      }
      SolverRow& row = rows[k];
      row.median_ms.push_back(median(v));
      row.p95_ms.push_back(percentile(v, 0.95));
      row.p99_ms.push_back(percentile(v, 0.99));
      row.max_ms.push_back(v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
      row.realtime.push_back(w.result.realtime_factor);
      row.misses.push_back(deadline_misses(w.solves));
      row.failures.push_back(failures);
      row.walk = w.result;
      row.iterations = iterations;
      row.solves = w.solves.size();
      row.statuses.clear();
      for (const hrom::SolveRecord& s : w.solves) row.statuses.push_back(s.status);
    }
  auto int_median = [](const std::vector<int>& v) {
    return median(std::vector<double>(v.begin(), v.end()));
  };
  std::printf("\nThe same walk on each NLP solver (mpc.solver), %d rounds in turn; medians over the rounds\n"
              "(iterations and errors of the last round; PD's RMS attitude error %.4f deg):\n\n"
              "%-16s %7s %7s %10s %9s %9s %9s %7s %8s %11s %9s %8s\n",
              rounds, pd_rms, "solver", "solves", "iter", "median[ms]", "p95[ms]", "p99[ms]", "max[ms]", "late",
              "failed", "RMS[deg]", "x PD's", "realtime");
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const SolverRow& row = rows[k];
    std::printf("%-16s %7zu %7ld %10.3f %9.3f %9.3f %9.3f %7.0f %8.0f %11.4f %9.3f %8.3f\n",
                names[k], row.solves, row.iterations, median(row.median_ms), median(row.p95_ms),
                median(row.p99_ms), median(row.max_ms), int_median(row.misses), int_median(row.failures),
                row.walk.rms_attitude_error_deg, row.walk.rms_attitude_error_deg / pd_rms, median(row.realtime));
  }
  for (std::size_t k = 0; k < kinds.size(); ++k)
    std::printf("%s statuses: %s\n", names[k], status_counts(rows[k].statuses).c_str());
  std::printf("interior_point / ipopt, median solve: %.3f, p99: %.3f\n",
              median(rows[2].median_ms) / median(rows[0].median_ms), median(rows[2].p99_ms) / median(rows[0].p99_ms));
  std::printf("interior_point / ipopt_reoptimize, median solve: %.3f, p99: %.3f\n",
              median(rows[2].median_ms) / median(rows[1].median_ms), median(rows[2].p99_ms) / median(rows[1].p99_ms));
  std::printf("ipopt_reoptimize / ipopt, median solve: %.3f, p99: %.3f\n",
              median(rows[1].median_ms) / median(rows[0].median_ms), median(rows[1].p99_ms) / median(rows[0].p99_ms));
}

/// The same receding problem from fd_states PD-walk states, solved with the exact AD
/// Jacobian and with dense central differences.
void fd_table(const hrom::Config& cfg, int fd_states) {
  // ---- exact vs finite-difference derivatives on the same receding problem ----
  struct StartState {
    double t = 0.0;
    hrom::State x = hrom::State::Zero();
    hrom::Vec4<double> wrench = hrom::Vec4<double>::Zero();
  };
  std::vector<StartState> starts;
  {
    const hrom::Mat4<double> A = cfg.model.thrusters.allocation_matrix();
    hrom::PdThrust pd(cfg.model, cfg.pd);
    double next = 0.2;
    hrom::run_walk(cfg, pd, [&](const hrom::WalkSample& s) {
      if (static_cast<int>(starts.size()) >= fd_states || s.t + 1e-9 < next) return;
      starts.push_back({s.t, s.x, A * s.thrust_N});
      next += 0.3;
    });
  }

  auto ocp = hrom::ThrustOcp::receding(hrom::planned_walk(cfg), hrom::receding_problem_options(cfg.ocp, cfg.mpc),
                                       cfg.mpc.horizon, cfg.mpc.intervals);
  // The controller's options, without its time limit (the FD solves take seconds).
  auto options = hrom::mpc_ipopt_options(cfg.mpc);
  options.erase("max_cpu_time");
  ocp->configure(cfg.mpc.hessian, cfg.mpc.max_iterations, cfg.mpc.tolerance, options);
  const int N = cfg.mpc.intervals;
  auto& tr = ocp->transcription();
  std::vector<FdRow> rows;
  for (const StartState& st : starts) {
    const hrom::ThrustOcpState x0 = hrom::ocp_state(st.x);
    ocp->set_start_state(st.t, x0);
    hrom::collocation::Guess guess;
    guess.states = x0.replicate(1, N + 1);
    guess.controls = Eigen::Vector4d(st.wrench).replicate(1, N + 1);
    guess.final_time = cfg.mpc.horizon;
    FdRow row;
    row.t = st.t;
    tr.set_jacobian_mode(hrom::collocation::JacobianMode::automatic);
    const hrom::collocation::Solution exact = ocp->solve(guess);
    row.exact_ms = 1e3 * exact.nlp.total_seconds;
    row.exact_iterations = exact.iterations();
    row.exact_status = exact.status();
    tr.set_jacobian_mode(hrom::collocation::JacobianMode::central_differences);
    const hrom::collocation::Solution fd = ocp->solve(guess);
    row.fd_ms = 1e3 * fd.nlp.total_seconds;
    row.fd_iterations = fd.iterations();
    row.fd_status = fd.status();
    rows.push_back(row);
  }
  tr.set_jacobian_mode(hrom::collocation::JacobianMode::automatic);

  std::printf("\nThe same receding problem from %zu PD-walk states (guess: x0 held, PD wrench),\n"
              "exact AD Jacobian vs dense central-difference Jacobian and gradient:\n\n",
              rows.size());
  std::printf("%7s  %6s %11s  %-28s %6s %11s  %s\n", "t [s]", "iter", "exact [ms]", "exact status",
              "iter", "FD [ms]", "FD status");
  std::vector<double> exact_ms, fd_ms, exact_it, fd_it;
  std::vector<std::string> exact_st, fd_st;
  for (const FdRow& row : rows) {
    std::printf("%7.3f  %6d %11.2f  %-28s %6d %11.2f  %s\n", row.t, row.exact_iterations,
                row.exact_ms, row.exact_status.c_str(), row.fd_iterations, row.fd_ms,
                row.fd_status.c_str());
    exact_ms.push_back(row.exact_ms);
    fd_ms.push_back(row.fd_ms);
    exact_it.push_back(row.exact_iterations);
    fd_it.push_back(row.fd_iterations);
    exact_st.push_back(row.exact_status);
    fd_st.push_back(row.fd_status);
  }
  std::printf("\n%-22s %12s %12s  %s\n", "mode", "median [ms]", "median iter", "statuses");
  std::printf("%-22s %12.2f %12.1f  %s\n", "exact (automatic)", median(exact_ms), median(exact_it),
              status_counts(exact_st).c_str());
  std::printf("%-22s %12.2f %12.1f  %s\n", "central differences", median(fd_ms), median(fd_it),
              status_counts(fd_st).c_str());
  const double exact_median = median(exact_ms);
  std::printf("\nfinite-difference solve / exact solve (medians) = %.1fx\n",
              exact_median > 0.0 ? median(fd_ms) / exact_median : 0.0);
}

int main(int argc, char** argv) {
  CLI::App app{"Receding-horizon thrust controller: solve-time distribution, exact vs FD derivatives"};
  int fd_states = 5;  // ~5 s per FD solve here: 5 keeps the run near 40 s
  bool skip_fd = false, loaded = false, solvers = false, whole_body = false;
  int rounds = 3;
  std::vector<std::string> overrides;
  app.add_option("--fd-states", fd_states,
                 "PD-walk states (t = 0.2, 0.5, ...) the exact / FD comparison solves from")
      ->check(CLI::PositiveNumber);
  app.add_flag("--skip-fd", skip_fd, "leave out the finite-difference comparison");
  app.add_flag("--loaded", loaded, "walk once more with one core kept busy beside it, and compare");
  app.add_option("--set", overrides, "KEY=VALUE config override, as hrom-walk's (e.g. mpc.latency=measured)");
  app.add_flag("--solvers", solvers, "walk on Ipopt (a new application per solve, then one kept: ReOptimizeTNLP) and the interior point in turn, and compare");
  app.add_flag("--whole-body", whole_body,
               "solve the whole-body plan (ocp.legs = free) of the walk too and print each step's iterations and "
               "time split into derivatives and solver (about two minutes)");
  app.add_option("--rounds", rounds, "walks per solver with --solvers (in turn; medians over them)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  hrom::Config cfg;
  try {
    cfg = hrom::load_config(hrom::default_config_path(), overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrom-bench-mpc: error: %s\n", e.what());
    return 2;
  }

  const MpcWalk walk = walk_tables(cfg);
  derivative_modes(cfg);

  if (loaded) loaded_table(cfg, walk);
  if (solvers) solver_table(cfg, rounds);
  if (whole_body && !whole_body_table(cfg)) return 1;
  if (skip_fd) return 0;

  fd_table(cfg, fd_states);
  return 0;
}
