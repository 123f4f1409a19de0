/// Gauss-Newton Hessian model, declared input subsets (running cost, path
/// constraints), two-sided path bounds and Transcription::modify.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/collocation/problem.hpp"
#include "hrom/collocation/transcription.hpp"
#include "collocation/dense_matrices.hpp"
#include "collocation/problems.hpp"
#include "support/derivative_check.hpp"

using namespace hrom::collocation;
using namespace hrom::collocation::test;

namespace {

/// Path constraint depending on x(0) and u(1) only (entries 0 and 4 of (x, u)).
struct SparsePath {
  template <class X, class U, class G>
  void operator()(const X& x, const U& u, G& g) const {
    g(0) = 4.0 - x(0) * x(0) - u(1) * u(1);
    g(1) = x(0) * u(1);
  }
};

/// L = |r|^2 with r linear in (x, u) (and independent of t).
struct LinearResidualCost {
  static constexpr int kResiduals = 3;
  template <class X, class U, class S, class R>
  void residual(const X& x, const U& u, const S&, R& r) const {
    r(0) = x(0) - 0.5 * x(1) + 0.2;
    r(1) = 2.0 * u(0) - x(2);
    r(2) = u(1) + 0.3 * x(0) - 1.0;
  }
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S& t) const {
    Eigen::Matrix<S, 3, 1> r;
    residual(x, u, t, r);
    return S(r.squaredNorm());
  }
};
/// L = |r|^2 with r nonlinear in (x, u) (and independent of t).
struct NonlinearResidualCost {
  static constexpr int kResiduals = 2;
  template <class X, class U, class S, class R>
  void residual(const X& x, const U& u, const S&, R& r) const {
    using std::sin;
    r(0) = sin(x(0)) * u(0) + x(1) * x(1);
    r(1) = x(2) * u(1) - x(0) * x(1);
  }
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S& t) const {
    Eigen::Matrix<S, 2, 1> r;
    residual(x, u, t, r);
    return S(r.squaredNorm());
  }
};

Eigen::VectorXd random_point(int n, int tf_index, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = uni(rng);
  y(tf_index) = 1.5 + 0.5 * uni(rng);
  return y;
}

double max_abs(const Eigen::MatrixXd& A) { return A.size() ? A.cwiseAbs().maxCoeff() : 0.0; }

}  // namespace

TEST_CASE("Gauss-Newton Hessian equals the exact one for knot-sum costs at lambda = 0",
          "[collocation][gauss_newton]") {
  auto p = make_problem<3, 2>(Wobbly{}, 4)
               .with_running_cost(WobblyCost{}, CostQuadrature::knot_sum)
               .with_terminal_cost(WobblyTerminal{});
  p.set_final_time_bounds(0.5, 3.0);
  p.t0 = 0.25;
  Transcription exact(p), gn(p);
  gn.set_hessian_model(HessianMode::gauss_newton);
  CHECK(gn.hessian_model() == HessianMode::gauss_newton);
  CHECK(gn.hessian_nonzeros() < exact.hessian_nonzeros());
  const Eigen::VectorXd lambda = Eigen::VectorXd::Zero(exact.num_constraints());
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::VectorXd y = random_point(exact.num_variables(), exact.layout().tf_index(), seed);
    const double sigma = 0.8;
    const Eigen::MatrixXd He = dense_hessian(exact, y, sigma, lambda);
    const Eigen::MatrixXd Hg = dense_hessian(gn, y, sigma, lambda);
    CHECK(max_abs(He) > 0.1);
    CHECK(max_abs(He - Hg) < 1e-10 * std::max(1.0, max_abs(He)));
  }
}

TEST_CASE("Gauss-Newton Hessian of a sum-of-squares running cost", "[collocation][gauss_newton]") {
  const int N = 3;
  SECTION("linear residual: equal to the exact Hessian at lambda = 0") {
    auto p = make_problem<3, 2>(Wobbly{}, N).with_running_cost(LinearResidualCost{}, CostQuadrature::knot_sum);
    p.set_final_time(1.3);
    Transcription exact(p), gn(p);
    gn.set_hessian_model(HessianMode::gauss_newton);
    const Eigen::VectorXd lambda = Eigen::VectorXd::Zero(exact.num_constraints());
    const Eigen::VectorXd y = random_point(exact.num_variables(), exact.layout().tf_index(), 7u);
    const Eigen::MatrixXd He = dense_hessian(exact, y, 1.0, lambda);
    const Eigen::MatrixXd Hg = dense_hessian(gn, y, 1.0, lambda);
    CHECK(max_abs(He) > 0.1);
    CHECK(max_abs(He - Hg) < 1e-10);
  }
  SECTION("nonlinear residual: 2 J^T J at each knot, symmetric positive semidefinite") {
    auto p = make_problem<3, 2>(Wobbly{}, N).with_running_cost(NonlinearResidualCost{}, CostQuadrature::knot_sum);
    p.set_final_time(1.3);
    Transcription gn(p);
    gn.set_hessian_model(HessianMode::gauss_newton);
    const Layout& L = gn.layout();
    const Eigen::VectorXd lambda = Eigen::VectorXd::Zero(gn.num_constraints());
    const Eigen::VectorXd y = random_point(gn.num_variables(), L.tf_index(), 8u);
    const double sigma = 0.9;
    const Eigen::MatrixXd H = dense_hessian(gn, y, sigma, lambda);
    CHECK(max_abs(H - H.transpose()) == 0.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
    CHECK(eig.eigenvalues().minCoeff() > -1e-10);
    const NonlinearResidualCost cost;
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(H.rows(), H.cols());
    for (int j = 0; j <= N; ++j) {
      Eigen::VectorXd xu(5);
      for (int k = 0; k < 5; ++k) xu(k) = y(L.knot_variable(j, k));
      auto r = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
        Eigen::Matrix<double, 2, 1> rr;
        cost.residual(Eigen::Vector3d(v.head(3)), Eigen::Vector2d(v.tail(2)), 0.0, rr);
        out = rr;
      };
      const Eigen::MatrixXd J = hrom::central_jacobian(r, xu, 2);
      const Eigen::MatrixXd B = 2.0 * sigma * J.transpose() * J;
      for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b) expected(L.knot_variable(j, a), L.knot_variable(j, b)) += B(a, b);
    }
    // Central differences of r: truncation O(h^2) ~ 1e-10 relative, so 1e-7 is loose.
    CHECK(max_abs(H - expected) < 1e-7 * std::max(1.0, max_abs(expected)));
  }
}

TEST_CASE("point_weighted_hessian_subset equals the full Hessian on declared inputs",
          "[collocation][gauss_newton]") {
  // f depends on z(0), z(2), z(4) only (z of size 6).
  const auto fun = [](const auto& z, auto& out) {
    using std::sin;
    out(0) = sin(z(0) * z(2)) + z(4) * z(4) * z(0);
    out(1) = z(2) * z(2) * z(2) - z(0) * z(4);
  };
  Eigen::Matrix<double, 6, 1> z;
  z << 0.3, -1.2, 0.7, 2.0, -0.4, 0.9;
  const Eigen::Vector2d w(0.6, -1.3);
  Eigen::Matrix<double, 6, 6> full, subset;
  point_weighted_hessian<2, 6>(fun, z, w, full);
  point_weighted_hessian_subset<2, 6>(fun, z, w, {0, 2, 4}, subset);
  CHECK(full.cwiseAbs().maxCoeff() > 0.1);
  CHECK((full - subset).cwiseAbs().maxCoeff() < 1e-12);
  for (int k : {1, 3, 5}) {
    CHECK(subset.row(k).cwiseAbs().maxCoeff() == 0.0);
    CHECK(subset.col(k).cwiseAbs().maxCoeff() == 0.0);
  }
  // Empty input set: a zero Hessian.
  point_weighted_hessian_subset<2, 6>(fun, z, w, {}, subset);
  CHECK(subset.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("declared path-constraint inputs shrink the Jacobian pattern, with two-sided path bounds",
          "[collocation][gauss_newton]") {
  const int N = 3;
  auto base = make_problem<3, 2>(Wobbly{}, N).with_running_cost(WobblyCost{}, CostQuadrature::knot_sum);
  base.set_final_time_bounds(0.5, 3.0);
  auto dense_p = base.with_path_constraint(SparsePath{}, 2);
  auto sparse_p = base.with_path_constraint(SparsePath{}, 2, {0, 4});
  sparse_p.path_bounds = {Eigen::Vector2d(-1.0, -2.0), Eigen::Vector2d(3.0, 0.5)};
  Transcription dense_tr(dense_p), sparse_tr(sparse_p);
  CHECK(sparse_tr.jacobian_nonzeros() < dense_tr.jacobian_nonzeros());
  const int n = sparse_tr.num_variables(), m = sparse_tr.num_constraints();
  const Eigen::VectorXd y = random_point(n, sparse_tr.layout().tf_index(), 11u);
  const Eigen::MatrixXd J = dense_jacobian(sparse_tr, y);
  auto c = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& out) {
    out.resize(m);
    sparse_tr.constraints(yy, out);
  };
  hrom::test::check_jacobian(c, y, J, 1e-6, "constraint Jacobian with declared path inputs");
  CHECK(max_abs(J - dense_jacobian(dense_tr, y)) < 1e-12);

  Eigen::VectorXd yl(n), yu(n), cl(m), cu(m);
  sparse_tr.bounds(yl, yu, cl, cu);
  const Layout& L = sparse_tr.layout();
  for (int j = 0; j <= N; ++j) {
    CHECK(cl(L.path_row(j)) == -1.0);
    CHECK(cl(L.path_row(j) + 1) == -2.0);
    CHECK(cu(L.path_row(j)) == 3.0);
    CHECK(cu(L.path_row(j) + 1) == 0.5);
  }
}

TEST_CASE("Transcription::modify re-reads bounds and refuses size changes", "[collocation][gauss_newton]") {
  auto p = make_problem<3, 2>(Wobbly{}, 3).with_running_cost(WobblyCost{}, CostQuadrature::knot_sum);
  Transcription tr(p);
  const int n = tr.num_variables(), m = tr.num_constraints();
  Eigen::VectorXd yl(n), yu(n), cl(m), cu(m);
  tr.bounds(yl, yu, cl, cu);
  CHECK(std::isinf(yl(0)));
  const Eigen::Vector3d x0(0.1, -0.2, 0.3);
  tr.modify([&](auto& q) { q.set_initial_state(x0); });
  tr.bounds(yl, yu, cl, cu);
  for (int k = 0; k < 3; ++k) {
    CHECK(yl(tr.layout().state_index(0) + k) == x0(k));
    CHECK(yu(tr.layout().state_index(0) + k) == x0(k));
  }
  CHECK(std::isinf(yl(tr.layout().state_index(1))));
  CHECK_THROWS_AS(tr.modify([](auto& q) { q.num_intervals = 5; }), std::invalid_argument);
}

TEST_CASE("validate rejects an out-of-range running_cost_inputs entry", "[collocation][gauss_newton]") {
  auto p = make_problem<3, 2>(Wobbly{}, 2);
  p.running_cost_inputs = {0, 5};  // 5 = t: allowed
  CHECK_NOTHROW(p.validate());
  p.running_cost_inputs = {0, 6};
  CHECK_THROWS_AS(p.validate(), std::invalid_argument);
  p.running_cost_inputs = {-1};
  CHECK_THROWS_AS(p.validate(), std::invalid_argument);
}
