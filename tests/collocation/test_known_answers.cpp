/// Known-answer tests: each problem has an exact solution the transcription must hit.
#include <catch2/catch.hpp>
#include <cmath>

#include "collocation/problems.hpp"

using namespace hrom::collocation;
using namespace hrom::collocation::test;

TEST_CASE("block move reproduces u = 6 - 12 t and cost 12", "[collocation]") {
  const int N = 10;
  const auto problem = block_move_problem(N);
  const Guess guess = linear_guess(problem, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 1.0);
  const Solution sol = solve(problem, guess);
  INFO("status " << sol.status());
  REQUIRE(sol.success());
  CHECK(sol.cost == Approx(12.0).epsilon(1e-7));
  for (int j = 0; j <= N; ++j) {
    const double t = sol.times(j);
    CHECK(sol.controls(0, j) == Approx(6.0 - 12.0 * t).margin(1e-6));
    // The exact state is the cubic 3 t^2 - 2 t^3: the interpolant reproduces it.
    CHECK(sol.states(0, j) == Approx(3 * t * t - 2 * t * t * t).margin(1e-7));
  }
  for (double t : {0.05, 0.33, 0.71}) {
    CHECK(sol.state(t)(0) == Approx(3 * t * t - 2 * t * t * t).margin(1e-7));
    CHECK(sol.control(t)(0) == Approx(6.0 - 12.0 * t).margin(1e-6));
  }
}

// With controls linear between knots the switch at t = 1 (knot N/2) is smeared
// over two intervals; the discrete optimum is exactly t_f = 2 / sqrt(1 - 4/(3 N^2))
// (u = +-1 except u_{N/2} = 0), within 1e-4 of 2 for even N >= 116.
TEST_CASE("minimum-time double integrator: t_f = 2, bang-bang", "[collocation]") {
  for (const int N : {20, 160}) {
  const auto problem = min_time_problem(N);
  const Guess guess = linear_guess(problem, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 1.0);
  const Solution sol = solve(problem, guess);
  INFO("N " << N << ", status " << sol.status() << ", t_f " << sol.final_time);
  REQUIRE(sol.success());
  const double discrete_optimum = 2.0 / std::sqrt(1.0 - 4.0 / (3.0 * N * N));
  CHECK(sol.final_time == Approx(discrete_optimum).margin(1e-7));
  if (N >= 116) CHECK(sol.final_time == Approx(2.0).margin(1e-4));
  CHECK(sol.cost == Approx(sol.final_time).margin(1e-12));
  // Full thrust away from the switch at t = 1 (the two knots next to it may blend).
  int saturated = 0;
  for (int j = 0; j <= N; ++j) {
    const double t = sol.times(j), u = sol.controls(0, j);
    if (std::abs(t - 1.0) < 1.5 * sol.final_time / N) continue;
    CHECK(u == Approx(t < 1.0 ? 1.0 : -1.0).margin(1e-5));
    ++saturated;
  }
  CHECK(saturated >= N - 4);
  CHECK(sol.controls(0, N / 2) == Approx(0.0).margin(1e-5));
  }
}

TEST_CASE("cart-pole swing-up converges from a naive guess", "[collocation]") {
  const int N = 30;
  const auto problem = cart_pole_problem(N);
  const Guess guess = linear_guess(problem, Eigen::Vector4d::Zero(),
                                   Eigen::Vector4d(1.0, 3.14159265358979323846, 0, 0), 2.0);
  const Solution sol = solve(problem, guess);
  INFO("status " << sol.status() << ", cost " << sol.cost << ", iterations " << sol.iterations());
  REQUIRE(sol.success());
  CHECK(sol.states(1, N) == Approx(3.14159265358979323846).margin(1e-8));
  CHECK(sol.states.row(0).cwiseAbs().maxCoeff() <= 2.0 + 1e-8);
  CHECK(sol.controls.cwiseAbs().maxCoeff() <= 20.0 + 1e-8);
  // Kelly's optimum is about 58.8 (N = 100); a coarser grid lands nearby.
  CHECK(sol.cost == Approx(58.8).epsilon(0.03));
  // The interpolant tracks the dynamics: the error estimate is small.
  const Eigen::MatrixXd err = interval_errors(problem, sol);
  CHECK(err.maxCoeff() < 5e-2);
}

/// x' = u, x(0) = 1, x(1) = 0, min 1/2 int (x^2 + u^2): x = sinh(1 - t) / sinh(1).
struct HalfQuadratic {
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S&) const {
    return S(0.5 * (x.squaredNorm() + u.squaredNorm()));
  }
};
struct Integrator {
  template <class S>
  void operator()(const Eigen::Matrix<S, 1, 1>&, const Eigen::Matrix<S, 1, 1>& u, const S&,
                  Eigen::Matrix<S, 1, 1>& xdot) const {
    xdot(0) = u(0);
  }
};

static double sinh_problem_state_error(int N) {
  auto problem = make_problem<1, 1>(Integrator{}, N).with_running_cost(HalfQuadratic{});
  problem.set_final_time(1.0);
  problem.set_initial_state(Eigen::VectorXd::Constant(1, 1.0));
  problem.set_final_state(Eigen::VectorXd::Constant(1, 0.0));
  const Guess guess = linear_guess(problem, Eigen::VectorXd::Constant(1, 1.0),
                                   Eigen::VectorXd::Constant(1, 0.0), 1.0);
  SolveOptions options;
  options.ipopt["tol"] = 1e-12;
  const Solution sol = solve(problem, guess, options);
  REQUIRE(sol.success());
  double err = 0.0;
  for (int j = 0; j <= N; ++j) {
    const double t = sol.times(j);
    err = std::max(err, std::abs(sol.states(0, j) - std::sinh(1.0 - t) / std::sinh(1.0)));
  }
  double ierr = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k / 200.0;
    ierr = std::max(ierr, std::abs(sol.state(t)(0) - std::sinh(1.0 - t) / std::sinh(1.0)));
  }
  // The interpolant between knots converges one order lower (its slopes use the
  // second-order controls); reported, not asserted.
  WARN("N = " << N << ": knot state error " << err << ", interpolant error " << ierr);
  return err;
}

TEST_CASE("state error falls at least 10x when N doubles", "[collocation]") {
  const double e8 = sinh_problem_state_error(8), e16 = sinh_problem_state_error(16);
  const double e32 = sinh_problem_state_error(32);
  INFO("max state error: N=8 " << e8 << ", N=16 " << e16 << ", N=32 " << e32
                               << "; ratios " << e8 / e16 << ", " << e16 / e32);
  CHECK(e8 / e16 >= 10.0);
  CHECK(e16 / e32 >= 10.0);
  CHECK(e32 < 1e-6);
  WARN("convergence ratios: " << e8 / e16 << ", " << e16 / e32);
}

namespace {
/// x_dot = u.
struct SingleIntegrator {
  template <class X, class U, class S, class XD>
  void operator()(const X&, const U& u, const S&, XD& xd) const {
    xd(0) = u(0);
  }
};
}  // namespace

// x_dot = u from rest at 0 to 1 in 1 s, u(0) = u(1) = 0, minimizing the integral of
// u_dot^2 alone (the control-rate cost): the continuous optimum is u = 6 t (1 - t) at
// cost 12. With controls linear between knots and Hermite-Simpson exact for them, the
// discrete problem is min sum (u_j+1 - u_j)^2 / h subject to h sum (u_j + u_j+1) / 2 = 1,
// whose optimum is exactly 12 N^2 / (N^2 - 1).
TEST_CASE("a control-rate cost alone reaches its discrete optimum 12 N^2 / (N^2 - 1)",
          "[collocation][control_rate]") {
  for (const int N : {10, 40}) {
    auto p = make_problem<1, 1>(SingleIntegrator{}, N);
    p.set_final_time(1.0);
    p.set_initial_state(Eigen::VectorXd::Zero(1));
    p.set_final_state(Eigen::VectorXd::Ones(1));
    p.initial_control = Bounds::fixed(Eigen::VectorXd::Zero(1));
    p.final_control = Bounds::fixed(Eigen::VectorXd::Zero(1));
    p.control_rate_weight = Eigen::MatrixXd::Identity(1, 1);
    const Solution sol = solve(p, linear_guess(p, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 1.0));
    INFO("N " << N << ", status " << sol.status());
    REQUIRE(sol.success());
    CHECK(sol.cost == Approx(12.0 * N * N / (N * N - 1.0)).epsilon(1e-8));
    CHECK(sol.control(0.5)(0) == Approx(1.5).epsilon(2.0 / (N * N)));
  }
}

namespace {
/// The brachistochrone from rest at the origin to (1, 0.5) m (y downward): x = (x, y, v),
/// u = the path's angle from the vertical, unbounded; minimum time.
struct Brachistochrone {
  double g = 9.81;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 1, 1>& u, const S& /*t*/,
                  Eigen::Matrix<S, 3, 1>& xdot) const {
    using std::cos;
    using std::sin;
    xdot(0) = x(2) * sin(u(0));
    xdot(1) = x(2) * cos(u(0));
    xdot(2) = g * cos(u(0));
  }
};
struct FinalTimeCost {
  template <class X, class S>
  S operator()(const X& /*x_N*/, const S& t_f) const {
    return t_f;
  }
};
}  // namespace

// The cycloid x = r (p - sin p), y = r (1 - cos p) through (1, 0.5) has p = 3.5083688 and
// r = 0.2586000 m, so T = p sqrt(r / g) = 0.5696196 s. A first guess whose angle turns
// once more than the cycloid's leads Ipopt to a converged point of a turning control:
// it meets the defects at the collocation points and misses the dynamics between them,
// which only the interval error shows.
TEST_CASE("brachistochrone: the cycloid's time, and a spurious optimum flagged by its interval error",
          "[collocation]") {
  const int N = 20;
  auto problem = make_problem<3, 1>(Brachistochrone{}, N).with_terminal_cost(FinalTimeCost{});
  problem.set_final_time_bounds(0.05, 10.0);
  problem.set_initial_state(Eigen::Vector3d::Zero());
  problem.fix_final_state(0, 1.0);
  problem.fix_final_state(1, 0.5);
  const auto guess = [&](double turns) {
    Guess g;
    g.final_time = 1.0;
    g.states.resize(3, N + 1);
    g.controls.resize(1, N + 1);
    for (int j = 0; j <= N; ++j) {
      const double s = static_cast<double>(j) / N;
      g.states.col(j) << s, 0.5 * s, std::sqrt(9.81 * s);
      g.controls(0, j) = (0.5 + 2.0 * turns) * 3.14159265358979323846 * s;
    }
    return g;
  };
  const double cycloid_time = 0.5696196;

  const Solution good = solve(problem, guess(0));
  INFO("good: " << good.status() << ", t_f " << good.final_time << ", worst interval error "
                << good.max_interval_error);
  REQUIRE(good.status() == "Solve_Succeeded");
  CHECK(good.final_time == Approx(cycloid_time).epsilon(1e-5));
  CHECK(good.accurate());
  CHECK(good.max_interval_error < 1e-5);
  CHECK(good.worst_interval >= 0);
  CHECK(good.accuracy_warning().empty());

  const Solution spurious = solve(problem, guess(1));
  INFO("spurious: " << spurious.status() << ", t_f " << spurious.final_time << ", worst interval error "
                    << spurious.max_interval_error);
  REQUIRE(spurious.success());
  CHECK(spurious.final_time > cycloid_time + 0.02);
  CHECK_FALSE(spurious.accurate());
  CHECK(spurious.max_interval_error > 1e4 * good.max_interval_error);
  CHECK_THAT(spurious.accuracy_warning(),
             Catch::Contains("worst interval error") && Catch::Contains("of 20") &&
                 Catch::Contains("is above the limit 0.001 ") &&
                 Catch::Contains("SolveOptions::max_interval_error"));

  // A limit of 0 measures nothing and flags nothing.
  SolveOptions unchecked;
  unchecked.max_interval_error = 0.0;
  const Solution plain = solve(problem, guess(1), unchecked);
  CHECK(plain.accurate());
  CHECK(plain.worst_interval == -1);
}
