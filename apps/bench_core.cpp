// hrom-bench-core: what the physics core costs. Prints one table of medians over
// repeated batches, all measured in this run: one dynamics evaluation and one RK4 step
// by the generic dynamics<double>() and by the walk's double fast path (FastDynamics
// with the stage trig cache), the 36 x 52 Jacobian of f by forward AD and by central
// finite differences (and their ratio), and the real-time factor of the default 3.5 s
// PD walk, bare and with hrom-walk's CSV rows (formatted in the loop, or on a thread);
// and one evaluation of the whole-body plan's NLP callbacks at the default size.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/control/whole_body_ocp.hpp"
#include "hrom/core/dynamics.hpp"
#include "sim/fast_dynamics.hpp"  // the simulator's private fast path (src/)
#include "hrom/integrators/rk4.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/csv_writer.hpp"
#include "hrom/io/output.hpp"
#include "hrom/io/walk_output.hpp"
#include "hrom/math/autodiff.hpp"
#include "hrom/math/finite_differences.hpp"
#include "hrom/sim/walk.hpp"

using namespace hrom;
using Clock = std::chrono::steady_clock;

namespace {

volatile double g_sink = 0.0;  // keeps the optimizer from removing measured work

/// The median of `v` (the upper one of an even count).
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// A stream buffer that discards what it is given, as /dev/null does.
class NullBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

/// Median over `batches` of the time per call of `fn` [s], each batch `n` calls.
double median_time(const std::function<void()>& fn, long n, int batches) {
  std::vector<double> t;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (long i = 0; i < n; ++i) fn();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / n);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// A mid-walk state: two feet on the ground, moving.
State sample_state(const Config& cfg) {
  State x = initial_state(cfg);
  vel(x) = Vec3<double>(0.1, 0.01, -0.02);
  omega(x) = Vec3<double>(0.05, -0.03, 0.01);
  legs_dot(x).setConstant(0.2);
  x(2) -= 0.001;
  leg(x, FR)(2) -= 0.02;  // one diagonal pair lifted
  leg(x, HL)(2) -= 0.02;
  return x;
}

/// Times per call of the whole-body plan's constraints, Jacobian and Lagrangian Hessian
/// on cfg.ocp.intervals intervals [s], at the initial state held at every knot, and the
/// NLP's sizes: what one interior-point iteration evaluates besides its factorization.
struct WholeBodyTimes {
  double constraints = 0.0, jacobian = 0.0, hessian = 0.0;
  int n = 0, m = 0, jacobian_nnz = 0, hessian_nnz = 0;
};

WholeBodyTimes whole_body_times(const Config& cfg, int batches) {
  WholeBodyOcp ocp(planned_walk(cfg), cfg.ocp);
  WholeBodyTranscription& t = ocp.transcription();
  t.set_hessian_model(solvers::HessianMode::exact);
  const int N = cfg.ocp.intervals;
  collocation::Guess g;
  g.states = initial_state(cfg).replicate(1, N + 1);
  g.controls = Eigen::MatrixXd::Zero(whole_body::kNu, N + 1);
  g.controls.bottomRows(4).setConstant(2.7);
  g.final_time = cfg.sim.duration;
  t.set_guess(g);
  // Two points in turn: the transcription keeps the last point's evaluations.
  const Eigen::VectorXd y0 = t.start_point(), y1 = y0 + Eigen::VectorXd::Constant(y0.size(), 1e-9);
  long calls = 0;
  const auto y = [&]() -> const Eigen::VectorXd& { return ++calls % 2 ? y1 : y0; };
  WholeBodyTimes r;
  r.n = t.num_variables();
  r.m = t.num_constraints();
  r.jacobian_nnz = t.jacobian_nonzeros();
  r.hessian_nnz = t.hessian_nonzeros();
  Eigen::VectorXd c(r.m), jac(r.jacobian_nnz), hess(r.hessian_nnz);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(r.m, 0.1);
  r.constraints = median_time([&] { t.constraints(y(), c); g_sink = c(0); }, 5, batches);
  r.jacobian = median_time([&] { t.jacobian_values(y(), jac); g_sink = jac(0); }, 2, batches);
  r.hessian = median_time([&] { t.hessian_values(y(), 1.0, lambda, hess); g_sink = hess(0); }, 1, batches);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int batches = 15;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--batches") && i + 1 < argc) batches = std::max(3, std::atoi(argv[++i]));

  Config cfg = load_config(default_config_path());
  const Model& model = cfg.model;
  const State x = sample_state(cfg);
  const LegInputVec<double> uL = LegInputVec<double>::Constant(0.5);
  const ThrustVec<double> T = ThrustVec<double>::Constant(2.7);
  State xd;

  const double t_dyn = median_time([&] { dynamics(model, x, uL, T, xd); g_sink = xd(20); }, 20000, batches);

  State xs = x;
  auto f = [&](const State& s, double, State& sd) { dynamics(model, s, uL, T, sd); };
  const double t_rk4 = median_time([&] { xs = x; rk4_step(f, 0.0, cfg.sim.dt, xs); g_sink = xs(2); }, 5000, batches);

  // The walk's path: FastDynamics, the EDF wrench once per step, the stage trig cache.
  const FastDynamics fast(model);
  const StateTrig trig_x = StateTrig::exact(x);
  const double t_fast = median_time([&] { fast(x, uL, T, xd, trig_x); g_sink = xd(20); }, 20000, batches);
  StageTrigCache cache;
  auto f_fast = [&](const State& s, double, State& sd) { fast(s, uL, fast.thrust(T), sd, cache.get(s)); };
  const double t_rk4_fast = median_time(
      [&] {
        xs = x;
        cache.new_step();
        rk4_step(f_fast, 0.0, cfg.sim.dt, xs);
        g_sink = xs(2);
      },
      5000, batches);

  // Jacobian of f(x, u) with u = (u_L, T): 36 x 52.
  HromDynamics dyn;
  dyn.model = model;
  constexpr int nx = HromDynamics::nx, nu = HromDynamics::nu, nz = nx + nu;
  using ADS = AD<nz>;
  Eigen::Matrix<double, nu, 1> u;
  u << uL, T;
  const ModelTpl<ADS> model_ad = model.cast<ADS>();
  Eigen::MatrixXd J_ad(nx, nz);
  const double t_ad = median_time(
      [&] {
        StateVec<ADS> x_ad, xd_ad;
        LegInputVec<ADS> uL_ad;
        ThrustVec<ADS> T_ad;
        for (int i = 0; i < nx; ++i) x_ad(i) = ADS(x(i), nz, i);
        for (int i = 0; i < 12; ++i) uL_ad(i) = ADS(uL(i), nz, nx + i);
        for (int i = 0; i < 4; ++i) T_ad(i) = ADS(T(i), nz, nx + 12 + i);
        dynamics(model_ad, x_ad, uL_ad, T_ad, xd_ad);
        for (int i = 0; i < nx; ++i) J_ad.row(i) = xd_ad(i).derivatives().transpose();
        g_sink = J_ad(20, 2);
      },
      500, batches);
  Eigen::VectorXd z(nz);
  z << x, u;
  auto f_z = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& y) {
    State xx = zz.head(nx), yy;
    dynamics<double>(model, xx, zz.segment<12>(nx), zz.tail<4>(), yy);
    y = yy;
  };
  Eigen::MatrixXd J_fd;
  const double t_fd = median_time([&] { J_fd = central_jacobian(f_z, z, nx); g_sink = J_fd(20, 2); }, 500, batches);
  const double jac_diff = (J_ad - J_fd).cwiseAbs().maxCoeff();

  // The default walk, PD controller: real-time factor, median of `batches` runs (about
  // 0.03 s each; on a shared machine a single run varies by 30 %). Beside it, the same
  // walk with hrom-walk's CSV rows (sim.output_rate, 103 numbers at 9 digits) into a
  // stream that discards them: formatted in the walk's loop, and by CsvRowWriter's thread.
  // Wall time from the walk's start to the last row formatted; the three variants
  // interleaved batch by batch.
  std::vector<double> rtf;
  WalkResult res;
  NullBuffer null_buffer;
  std::ostream null_stream(&null_buffer);
  const CsvFormatter fmt;
  const std::size_t columns = walk_csv_columns().size();
  std::vector<double> t_bare, t_inline, t_thread;
  for (int b = 0; b < batches; ++b) {
    std::vector<double> values;
    std::string line;
    PdThrust pd0(cfg.model, cfg.pd), pd1(cfg.model, cfg.pd), pd2(cfg.model, cfg.pd);
    auto t0 = Clock::now();
    res = run_walk(cfg, pd0);
    t_bare.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    rtf.push_back(res.realtime_factor);
    t0 = Clock::now();
    run_walk(cfg, pd1, [&](const WalkSample& s) {
      walk_csv_values(s, values);
      fmt.row(line, values.data(), values.size());
      null_stream << line << '\n';
    });
    t_inline.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    CsvRowWriter rows(null_stream, fmt, columns);
    run_walk(cfg, pd2, [&](const WalkSample& s) {
      walk_csv_values(s, values);
      rows.push(values.data());
    });
    rows.finish();
    t_thread.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const double w_bare = median_of(t_bare), w_inline = median_of(t_inline), w_thread = median_of(t_thread);
  const WholeBodyTimes wb = whole_body_times(cfg, batches);

  const char* arch = HROM_ARCH_NAME;
  std::printf("hrom-bench-core: medians of %d batches, this machine, this run; built for %s%s\n", batches,
              *arch ? "-march=" : "the compiler's default CPU", arch);
  std::printf("%-44s %14s\n", "what", "time");
  std::printf("%-44s %11.3f us\n", "dynamics f(x, u_L, T), double", t_dyn * 1e6);
  std::printf("%-44s %11.3f us\n", "RK4 step (4 evaluations)", t_rk4 * 1e6);
  std::printf("%-44s %11.3f us\n", "dynamics, double fast path (FastDynamics)", t_fast * 1e6);
  std::printf("%-44s %11.3f us\n", "RK4 step, fast path + stage trig (the walk)", t_rk4_fast * 1e6);
  std::printf("%-44s %11.3f us\n", "Jacobian 36x52, forward AD (AD<52>)", t_ad * 1e6);
  std::printf("%-44s %11.3f us\n", "Jacobian 36x52, central differences", t_fd * 1e6);
  std::printf("%-44s %11.2f x\n", "ratio FD / AD", t_fd / t_ad);
  std::printf("%-44s %11.2e\n", "max |J_AD - J_FD|", jac_diff);
  std::printf("%-44s %11.1f x  (%.3f s wall for %.2f s, dt = %g s, %ld steps)\n",
              "3.5 s PD walk, real-time factor", median_of(rtf), res.wall_time_s, res.duration_s, cfg.sim.dt,
              res.steps);
  std::printf("%-44s %11.1f x  (%.4f s, %.2f x the walk without CSV)\n", "  CSV rows formatted in the walk's loop",
              res.duration_s / w_inline, w_inline, w_inline / w_bare);
  std::printf("%-44s %11.1f x  (%.4f s, %.2f x the walk without CSV)\n", "  CSV rows by CsvRowWriter's thread",
              res.duration_s / w_thread, w_thread, w_thread / w_bare);
  std::printf("whole-body plan, %d intervals (n = %d, m = %d, %d + %d nonzeros):\n", cfg.ocp.intervals, wb.n, wb.m,
              wb.jacobian_nnz, wb.hessian_nnz);
  std::printf("%-44s %11.3f ms\n", "  constraints", wb.constraints * 1e3);
  std::printf("%-44s %11.3f ms\n", "  constraint Jacobian (forward AD)", wb.jacobian * 1e3);
  std::printf("%-44s %11.3f ms\n", "  Lagrangian Hessian (Dual2 by terms)", wb.hessian * 1e3);
  return 0;
}
