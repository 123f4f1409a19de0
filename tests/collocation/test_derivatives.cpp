/// Derivative tests: constraint Jacobian and Lagrangian Hessian against central
/// differences (the shared harness), and Ipopt's own derivative checker.
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "collocation/dense_matrices.hpp"
#include "collocation/problems.hpp"
#include "support/derivative_check.hpp"

using namespace hrom::collocation;
using namespace hrom::collocation::test;

namespace {

/// A file name in the temp directory unique to this run (parallel builds and
/// ctest -j must not share Ipopt's output file).
std::string temp_file(const std::string& stem) {
  std::random_device rd;
  return (std::filesystem::temp_directory_path() /
          (stem + "_" + std::to_string(rd()) + ".txt"))
      .string();
}

template <class P>
void check_derivatives_at_random_points(Transcription<P>& tr, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int n = tr.num_variables(), m = tr.num_constraints();
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y(i) = uni(rng);
    y(tr.layout().tf_index()) = 1.5 + 0.5 * uni(rng);
    Eigen::VectorXd lambda(m);
    for (int i = 0; i < m; ++i) lambda(i) = uni(rng);
    const double sigma = 0.7 + 0.2 * uni(rng);

    // Constraint Jacobian (sparse triplets -> dense).
    const Eigen::MatrixXd J = dense_jacobian(tr, y);
    auto constraints = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& c) {
      c.resize(m);
      tr.constraints(yy, c);
    };
    hrom::test::check_jacobian(constraints, y, J, 1e-6, "constraint Jacobian");

    // Objective gradient.
    Eigen::VectorXd grad(n);
    tr.objective_gradient(y, grad);
    auto objective = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& f) {
      f.resize(1);
      f(0) = tr.objective(yy);
    };
    hrom::test::check_jacobian(objective, y, grad.transpose(), 1e-6, "objective gradient");

    // Hessian of the Lagrangian vs central differences of its exact gradient.
    IndexVec rows, cols;
    tr.hessian_structure(rows, cols);
    for (Eigen::Index e = 0; e < rows.size(); ++e) REQUIRE(rows(e) >= cols(e));
    const Eigen::MatrixXd H = dense_hessian(tr, y, sigma, lambda);
    auto lagrangian_gradient = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& g) {
      Eigen::VectorXd gf(n), jv(tr.jacobian_nonzeros());
      tr.objective_gradient(yy, gf);
      tr.jacobian_values(yy, jv);
      g = sigma * gf;
      IndexVec jr, jc;
      tr.jacobian_structure(jr, jc);
      for (Eigen::Index e = 0; e < jr.size(); ++e) g(jc(e)) += lambda(jr(e)) * jv(e);
    };
    hrom::test::check_jacobian(lagrangian_gradient, y, H, 1e-6, "Lagrangian Hessian");
  }
}

auto wobbly_problem(int N, CostQuadrature q) {
  auto p = make_problem<3, 2>(Wobbly{}, N)
               .with_running_cost(WobblyCost{}, q)
               .with_terminal_cost(WobblyTerminal{})
               .with_path_constraint(WobblyPath{}, 2)
               .with_boundary_constraint(WobblyBoundary{}, Eigen::Vector2d(0.0, -1.0),
                                         Eigen::Vector2d(0.0, 1.0));
  p.set_final_time_bounds(0.5, 3.0);
  p.t0 = 0.25;
  Eigen::VectorXd tau(N + 1);
  for (int j = 0; j <= N; ++j) tau(j) = std::pow(static_cast<double>(j) / N, 1.3);
  p.tau = tau;
  return p;
}

}  // namespace

TEST_CASE("Jacobian and Hessian match central differences (Simpson cost, free t_f)",
          "[collocation][derivatives]") {
  Transcription tr(wobbly_problem(4, CostQuadrature::simpson));
  check_derivatives_at_random_points(tr, 1u);
}

TEST_CASE("Jacobian and Hessian match central differences (knot-sum cost, free t_f)",
          "[collocation][derivatives]") {
  Transcription tr(wobbly_problem(3, CostQuadrature::knot_sum));
  check_derivatives_at_random_points(tr, 2u);
}

TEST_CASE("Jacobian and Hessian match central differences (cart-pole, fixed t_f)",
          "[collocation][derivatives]") {
  Transcription tr(cart_pole_problem(5));
  // 4 states and 1 control are among the compiled sizes: fixed-size assembly.
  static_assert(std::is_base_of_v<TranscriptionCore<4, 1>, decltype(tr)>);
  check_derivatives_at_random_points(tr, 3u);
}

TEST_CASE("declared boundary inputs: the same Hessian on a smaller pattern", "[collocation][derivatives]") {
  // b = (x_0, x_N, t_f) with nx = 3: the terminal cost reads x_N and t_f, the boundary
  // constraint x_0(0), x_0(2), x_N(1), x_N(2) and t_f; x_0(1) (entry 1) is not read.
  auto declared = wobbly_problem(3, CostQuadrature::simpson);
  declared.boundary_inputs = {6, 0, 2, 3, 4, 5};  // any order
  Transcription all(wobbly_problem(3, CostQuadrature::simpson));
  Transcription tr(declared);
  // x_0 meets x_N in the boundary block only (N = 3): x_0(1)'s three pairs with x_N go.
  CHECK(tr.hessian_nonzeros() == all.hessian_nonzeros() - 3);
  check_derivatives_at_random_points(tr, 6u);
  const int n = tr.num_variables(), m = tr.num_constraints();
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, -0.7, 0.8).array() + 0.1;
  Eigen::VectorXd yy = y;
  yy(tr.layout().tf_index()) = 1.6;
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(m, 0.9, -0.6);
  for (HessianMode h : {HessianMode::exact, HessianMode::gauss_newton}) {
    tr.set_hessian_model(h);
    all.set_hessian_model(h);
    const Eigen::MatrixXd Hd = dense_hessian(tr, yy, 0.8, lambda), Ha = dense_hessian(all, yy, 0.8, lambda);
    CHECK((Hd - Ha).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + Ha.cwiseAbs().maxCoeff()));
  }
}

namespace {
using hrom::collocation::examples::CartPoleUndeclared;
/// The cart-pole declaring too few entries: the pole angle (entry 1), which it reads, is
/// left out.
struct CartPoleMisdeclared : CartPoleUndeclared {
  static constexpr std::array<int, 3> kInputs = {2, 3, 4};
};
/// L = x_0^2 + u^2: reads the cart's position, which the dynamics do not.
struct PositionAndEffort {
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S&) const {
    return S(x(0) * x(0) + u.squaredNorm());
  }
};
/// The cart-pole swing-up with free t_f in [1.5, 2.5] and running cost `cost`.
template <class F, class L>
auto free_time_cart_pole(F f, L cost, std::vector<int> cost_inputs) {
  auto p = make_problem<4, 1>(f, 4).with_running_cost(cost, CostQuadrature::simpson, std::move(cost_inputs));
  p.set_final_time_bounds(1.5, 2.5);
  return p;
}
/// The exact Hessian of the Lagrangian of tr at one fixed point.
template <class P>
Eigen::MatrixXd hessian_at_fixed_point(Transcription<P>& tr) {
  const int n = tr.num_variables(), m = tr.num_constraints();
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, -0.9, 0.7).array().sin();
  y(tr.layout().tf_index()) = 1.9;
  return dense_hessian(tr, y, 0.8, Eigen::VectorXd::LinSpaced(m, 0.6, -1.1));
}
}  // namespace

TEST_CASE("dynamics that declare their inputs: the same Hessian in fewer directions",
          "[collocation][derivatives]") {
  using Declared = decltype(free_time_cart_pole(CartPole{}, ControlEffort{}, {}));
  using Undeclared = decltype(free_time_cart_pole(CartPoleUndeclared{}, ControlEffort{}, {}));
  static_assert(Transcription<Declared>::kDynamicsInDeclaredDirections);
  static_assert(Transcription<Declared>::kDynamicsInputs == 4);
  static_assert(!Transcription<Undeclared>::kDynamicsInDeclaredDirections);
  // Running costs that read entries among the dynamics' (one pass for f and L: the cost
  // declares {4}), may read any (undeclared: L on its own) or read one the dynamics do not
  // (x_0, entry 0: L on its own).
  const std::vector<int> effort_only = {4}, position_and_effort = {0, 4};
  SECTION("a cost on the force, declared") {
    Transcription tr(free_time_cart_pole(CartPole{}, ControlEffort{}, effort_only));
    Transcription ref(free_time_cart_pole(CartPoleUndeclared{}, ControlEffort{}, effort_only));
    const Eigen::MatrixXd H = hessian_at_fixed_point(tr), H_ref = hessian_at_fixed_point(ref);
    CHECK((H - H_ref).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + H_ref.cwiseAbs().maxCoeff()));
    check_derivatives_at_random_points(tr, 11u);
  }
  SECTION("a cost on the force, undeclared") {
    Transcription tr(free_time_cart_pole(CartPole{}, ControlEffort{}, {}));
    Transcription ref(free_time_cart_pole(CartPoleUndeclared{}, ControlEffort{}, {}));
    const Eigen::MatrixXd H = hessian_at_fixed_point(tr), H_ref = hessian_at_fixed_point(ref);
    CHECK((H - H_ref).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + H_ref.cwiseAbs().maxCoeff()));
    check_derivatives_at_random_points(tr, 12u);
  }
  SECTION("a cost on an entry the dynamics do not read") {
    Transcription tr(free_time_cart_pole(CartPole{}, PositionAndEffort{}, position_and_effort));
    Transcription ref(free_time_cart_pole(CartPoleUndeclared{}, PositionAndEffort{}, position_and_effort));
    const Eigen::MatrixXd H = hessian_at_fixed_point(tr), H_ref = hessian_at_fixed_point(ref);
    CHECK((H - H_ref).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + H_ref.cwiseAbs().maxCoeff()));
    // The position's second derivative (2 sigma times the quadrature weights) is there.
    CHECK(H(0, 0) > 0.1);
    check_derivatives_at_random_points(tr, 13u);
  }
  SECTION("a declaration that leaves out an entry read gives another Hessian") {
    // The declaration is trusted, not checked: this is what a wrong one costs.
    Transcription tr(free_time_cart_pole(CartPoleMisdeclared{}, ControlEffort{}, effort_only));
    Transcription ref(free_time_cart_pole(CartPoleUndeclared{}, ControlEffort{}, effort_only));
    const Eigen::MatrixXd H = hessian_at_fixed_point(tr), H_ref = hessian_at_fixed_point(ref);
    CHECK((H - H_ref).cwiseAbs().maxCoeff() > 1e-3 * H_ref.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("a terminal cost without a boundary constraint: derivatives in the point's AD types",
          "[collocation][derivatives]") {
  // phi(x_N, t_f) alone is differentiated with the AD types of the point (nz = 6 > nx + 1),
  // not of the boundary point (nb = 7): the same derivatives, checked against differences,
  // with every boundary entry and with a declared subset of them.
  auto p = make_problem<3, 2>(Wobbly{}, 3)
               .with_running_cost(WobblyCost{}, CostQuadrature::simpson)
               .with_terminal_cost(WobblyTerminal{});
  p.set_final_time_bounds(0.5, 3.0);
  Transcription tr(p);
  // 3 states and 2 controls are not among the library's compiled sizes: run-time-size assembly.
  static_assert(std::is_base_of_v<TranscriptionCore<Eigen::Dynamic, Eigen::Dynamic>, decltype(tr)>);
  check_derivatives_at_random_points(tr, 11u);
  p.boundary_inputs = {3, 4, 5, 6};  // x_N and t_f
  Transcription declared(p);
  CHECK(declared.hessian_nonzeros() < tr.hessian_nonzeros());
  check_derivatives_at_random_points(declared, 12u);
  tr.set_hessian_model(HessianMode::gauss_newton);
  declared.set_hessian_model(HessianMode::gauss_newton);
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(tr.num_variables(), -0.6, 0.9);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Zero(tr.num_constraints());
  const Eigen::MatrixXd Ha = dense_hessian(tr, y, 0.8, lambda), Hd = dense_hessian(declared, y, 0.8, lambda);
  CHECK((Hd - Ha).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + Ha.cwiseAbs().maxCoeff()));
  CHECK(Ha.cwiseAbs().maxCoeff() > 0.0);
}

TEST_CASE("boundary inputs are checked and fixed by the pattern", "[collocation][derivatives]") {
  auto p = wobbly_problem(2, CostQuadrature::simpson);
  p.boundary_inputs = {0, 7};  // 2 nx + 1 = 7 entries: 7 is outside
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("boundary_inputs entry 7 is outside"));
  p.boundary_inputs = {3, 3};
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("boundary_inputs entry 3 is repeated"));
  p.boundary_inputs = {};
  Transcription tr(p);
  CHECK_THROWS_WITH(tr.modify([](auto& q) { q.boundary_inputs = {0, 1}; }),
                    Catch::Contains("changed declared inputs"));
}

TEST_CASE("derivatives on threads are the same bits as on one", "[collocation][derivatives]") {
  Transcription one(wobbly_problem(7, CostQuadrature::simpson)), two(wobbly_problem(7, CostQuadrature::simpson));
  two.set_threads(2);
  CHECK(two.threads() == 2);
  const int n = one.num_variables(), m = one.num_constraints();
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, -0.9, 0.7);
  y(one.layout().tf_index()) = 1.3;
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(m, -0.5, 0.8);
  Eigen::VectorXd j1(one.jacobian_nonzeros()), j2(two.jacobian_nonzeros()), g1(n), g2(n);
  Eigen::VectorXd h1(one.hessian_nonzeros()), h2(two.hessian_nonzeros());
  one.jacobian_values(y, j1);
  two.jacobian_values(y, j2);
  one.objective_gradient(y, g1);
  two.objective_gradient(y, g2);
  one.hessian_values(y, 0.9, lambda, h1);
  two.hessian_values(y, 0.9, lambda, h2);
  CHECK((j1.array() == j2.array()).all());
  CHECK((g1.array() == g2.array()).all());
  CHECK((h1.array() == h2.array()).all());
  CHECK_THROWS_WITH(two.set_threads(0), Catch::Contains("set_threads needs n >= 1, got 0"));
  CHECK(two.threads() == 2);  // unchanged by the refused call
  two.set_threads(1);
  CHECK(two.threads() == 1);
}

TEST_CASE("finite-difference Jacobian mode agrees with AD", "[collocation][derivatives]") {
  Transcription tr(wobbly_problem(3, CostQuadrature::simpson));
  const int n = tr.num_variables();
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, -0.8, 0.9);
  y(tr.layout().tf_index()) = 1.7;
  Eigen::VectorXd ad(tr.jacobian_nonzeros()), fd(tr.jacobian_nonzeros()), gad(n), gfd(n);
  tr.jacobian_values(y, ad);
  tr.objective_gradient(y, gad);
  tr.set_jacobian_mode(JacobianMode::central_differences);
  tr.jacobian_values(y, fd);
  tr.objective_gradient(y, gfd);
  CHECK((ad - fd).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, ad.cwiseAbs().maxCoeff()));
  CHECK((gad - gfd).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, gad.cwiseAbs().maxCoeff()));
}

TEST_CASE("Ipopt's second-order derivative checker reports no errors",
          "[collocation][derivatives]") {
  const auto problem = wobbly_problem(4, CostQuadrature::simpson);
  Transcription tr(problem);
  // A start point away from zero so every derivative term is exercised.
  Eigen::VectorXd y = 0.3 * Eigen::VectorXd::LinSpaced(tr.num_variables(), -1.0, 1.0);
  y(tr.layout().tf_index()) = 1.4;
  tr.set_start(y);
  const std::string file = temp_file("hrom_collocation_derivative_check");
  std::remove(file.c_str());
  SolveOptions options;
  options.ipopt["derivative_test"] = std::string("second-order");
  options.ipopt["derivative_test_tol"] = 1e-5;
  options.ipopt["max_iter"] = 0;
  options.ipopt["output_file"] = file;
  options.ipopt["file_print_level"] = 5;
  solve_nlp(tr, options);
  std::ifstream in(file);
  REQUIRE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  const std::string log = text.str();
  in.close();
  std::remove(file.c_str());
  INFO(log.substr(0, 4000));
  CHECK(log.find("Starting derivative checker for second derivatives") != std::string::npos);
  CHECK(log.find("No errors detected by derivative checker") != std::string::npos);
  CHECK(log.find("Derivative checker detected") == std::string::npos);
}

TEST_CASE("the derivative checker does catch a wrong derivative", "[collocation][derivatives]") {
  // Guards the test above: a deliberately wrong Jacobian must be reported.
  struct Wrong : NlpInterface {
    int num_variables() const override { return 1; }
    int num_constraints() const override { return 1; }
    int jacobian_nonzeros() const override { return 1; }
    int hessian_nonzeros() const override { return 1; }
    void bounds(VecRef yl, VecRef yu, VecRef cl, VecRef cu) const override {
      yl(0) = -10; yu(0) = 10; cl(0) = -kInfinity; cu(0) = 5;
    }
    Eigen::VectorXd start_point() const override { return Eigen::VectorXd::Constant(1, 0.7); }
    double objective(const ConstVecRef& y) override { return y(0) * y(0); }
    void objective_gradient(const ConstVecRef& y, VecRef g) override { g(0) = 2 * y(0); }
    void constraints(const ConstVecRef& y, VecRef c) override { c(0) = y(0) * y(0) * y(0); }
    void jacobian_structure(IndexVec& r, IndexVec& c) const override {
      r = IndexVec::Zero(1); c = IndexVec::Zero(1);
    }
    void jacobian_values(const ConstVecRef& y, VecRef v) override { v(0) = 2 * y(0) * y(0); }
    void hessian_structure(IndexVec& r, IndexVec& c) const override {
      r = IndexVec::Zero(1); c = IndexVec::Zero(1);
    }
    void hessian_values(const ConstVecRef& y, double s, const ConstVecRef& l, VecRef v) override {
      v(0) = 2 * s + 6 * l(0) * y(0);
    }
  } wrong;
  const std::string file = temp_file("hrom_collocation_derivative_check_wrong");
  std::remove(file.c_str());
  SolveOptions options;
  options.ipopt["derivative_test"] = std::string("second-order");
  options.ipopt["max_iter"] = 0;
  options.ipopt["output_file"] = file;
  options.ipopt["file_print_level"] = 5;
  solve_nlp(wrong, options);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::remove(file.c_str());
  CHECK(text.str().find("No errors detected by derivative checker") == std::string::npos);
  CHECK(text.str().find("Derivative checker detected") != std::string::npos);
}

namespace {
/// 12 states, 4 inputs (the MPC size): the boundary slice (25 directions) takes the
/// dynamic-size second-order AD path, the points (17) the fixed-size one.
struct Coupled12 {
  template <class S>
  void operator()(const Eigen::Matrix<S, 12, 1>& x, const Eigen::Matrix<S, 4, 1>& u, const S& t,
                  Eigen::Matrix<S, 12, 1>& xdot) const {
    using std::cos;
    using std::sin;
    for (int i = 0; i < 12; ++i)
      xdot(i) = sin(x((i + 1) % 12)) * u(i % 4) + 0.1 * x(i) * x((i + 5) % 12) + cos(t) * x(i);
  }
};
struct Terminal12 {
  template <class X, class S>
  S operator()(const X& x, const S& tf) const {
    S c(0.0);
    for (int i = 0; i < 12; ++i) c += x(i) * x(i) * tf;
    return c;
  }
};
struct Boundary12 {
  template <class X, class S, class R>
  void operator()(const X& x0, const X& xN, const S& tf, R& r) const {
    r(0) = x0(0) * xN(11) - tf * xN(3);
  }
};
struct DynamicWobbly {
  template <class S>
  void operator()(const hrom::VecX<S>& x, const hrom::VecX<S>& u, const S& t,
                  hrom::VecX<S>& xdot) const {
    using std::sin;
    xdot(0) = x(1) * x(1) + sin(t * u(0));
    xdot(1) = u(0) * x(0) - u(1);
  }
};
struct DynamicCost {
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S&) const {
    return S(u(0) * u(1) + x(0) * x(1) * u(1));
  }
};
struct DynamicTerminal {
  template <class X, class S>
  S operator()(const X& x, const S& tf) const {
    return S(x(0) * x(1) * tf * tf);
  }
};
}  // namespace

TEST_CASE("Jacobian and Hessian match central differences (12 states, 4 inputs)",
          "[collocation][derivatives]") {
  auto p = make_problem<12, 4>(Coupled12{}, 2)
               .with_running_cost(WobblyCost{})
               .with_terminal_cost(Terminal12{})
               .with_boundary_constraint(Boundary12{}, Eigen::VectorXd::Zero(1),
                                         Eigen::VectorXd::Zero(1));
  p.set_final_time_bounds(0.5, 3.0);
  Transcription tr(p);
  check_derivatives_at_random_points(tr, 4u);
}

TEST_CASE("Jacobian and Hessian match central differences (run-time sizes)",
          "[collocation][derivatives]") {
  auto p = make_problem<Eigen::Dynamic, Eigen::Dynamic>(DynamicWobbly{}, 3, 2, 2)
               .with_running_cost(DynamicCost{})
               .with_terminal_cost(DynamicTerminal{});
  p.set_final_time_bounds(0.5, 3.0);
  Transcription tr(p);
  check_derivatives_at_random_points(tr, 5u);
}

namespace {
/// x_dot = (x_1 + u_0, u_1 - x_0 / 2): linear, so its defects have no curvature.
struct LinearTwoByTwo {
  template <class X, class U, class S, class XD>
  void operator()(const X& x, const U& u, const S&, XD& xd) const {
    xd(0) = x(1) + u(0);
    xd(1) = u(1) - S(0.5) * x(0);
  }
};

/// A 2x2 positive definite weight with a coupling term, for the control-rate cost.
Eigen::MatrixXd rate_weight() {
  Eigen::MatrixXd W(2, 2);
  W << 2.0, 0.5, 0.5, 1.0;
  return W;
}
}  // namespace

TEST_CASE("a control-rate cost: Jacobian and Hessian match central differences (free t_f)",
          "[collocation][derivatives][control_rate]") {
  for (const CostQuadrature q : {CostQuadrature::simpson, CostQuadrature::knot_sum}) {
    auto p = wobbly_problem(4, q);
    p.control_rate_weight = rate_weight();
    Transcription tr(p);
    check_derivatives_at_random_points(tr, 6u);
  }
}

TEST_CASE("a control-rate cost: the Gauss-Newton Hessian holds it exactly, on its own pattern",
          "[collocation][derivatives][control_rate][gauss_newton]") {
  // No running cost and linear dynamics: in the knots' states and controls the
  // Lagrangian's Hessian is the rate cost's alone (the defects are linear in them for a
  // given t_f), which both Hessian models must return whole. The t_f row differs: the
  // Gauss-Newton model drops the defects' t_f terms.
  auto p = make_problem<2, 2>(LinearTwoByTwo{}, 5);
  p.set_final_time_bounds(0.5, 3.0);
  p.control_rate_weight = rate_weight();
  Transcription exact(p), gn(p);
  gn.set_hessian_model(HessianMode::gauss_newton);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd y(exact.num_variables()), lambda(exact.num_constraints());
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = uni(rng);
  y(exact.layout().tf_index()) = 1.7;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda(i) = uni(rng);
  const Eigen::MatrixXd He = dense_hessian(exact, y, 0.8, lambda), Hg = dense_hessian(gn, y, 0.8, lambda);
  const Eigen::Index n = He.rows() - 1;  // t_f is the last variable
  CHECK((He.topLeftCorner(n, n) - Hg.topLeftCorner(n, n)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(He.topLeftCorner(n, n).cwiseAbs().maxCoeff() > 0.1);
  // The coupling of u_0 with u_1 (knots 0 and 1) is in the Gauss-Newton pattern.
  const int u0 = gn.layout().control_index(0), u1 = gn.layout().control_index(1);
  CHECK(Hg(u1, u0) != 0.0);
}

TEST_CASE("control_rate_weight is checked", "[collocation][control_rate]") {
  auto p = wobbly_problem(2, CostQuadrature::simpson);
  p.control_rate_weight = Eigen::MatrixXd::Identity(3, 3);
  CHECK_THROWS_WITH(Transcription(p), Catch::Contains("control_rate_weight is 3x3, not nu x nu = 2x2"));
  p.control_rate_weight = -Eigen::MatrixXd::Identity(2, 2);
  CHECK_THROWS_WITH(Transcription(p), Catch::Contains("positive semidefinite"));
  Eigen::MatrixXd asym(2, 2);
  asym << 1.0, 0.5, 0.0, 1.0;
  p.control_rate_weight = asym;
  CHECK_THROWS_WITH(Transcription(p), Catch::Contains("symmetric"));
  // Turning it on or off changes the Hessian's pattern: modify() refuses.
  p.control_rate_weight = Eigen::MatrixXd();
  Transcription tr(p);
  CHECK_THROWS_WITH(tr.modify([](auto& q) { q.control_rate_weight = Eigen::MatrixXd::Identity(2, 2); }),
                    Catch::Contains("sparsity pattern"));
}
