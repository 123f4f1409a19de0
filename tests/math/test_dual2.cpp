// Dual2, the second-order forward AD scalar: every elementary function and operator
// against second-order central differences of the double function, and against
// Eigen's nested AutoDiffScalar (an independent implementation) where Eigen has the
// function; the collocation's weighted point Hessian by both engines.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/math/autodiff.hpp"
#include "hrom/math/dual2.hpp"

namespace {

using hrom::Dual2;
using D = Dual2<2>;
using Inner = hrom::AD<2>;
using Nested = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, 2, 1>>;

/// Value, gradient and Hessian of a function of (x, y).
struct Derivs {
  double value = 0.0;
  Eigen::Vector2d gradient;
  Eigen::Matrix2d hessian;
};

template <class F>
Derivs by_dual2(const F& f, double x, double y) {
  const D r = f(D::variable(x, 0), D::variable(y, 1));
  Derivs d;
  d.value = r.value();
  d.gradient << r.gradient(0), r.gradient(1);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) d.hessian(i, j) = r.hessian(i, j);
  return d;
}

Nested nested_variable(double v, int i) {
  Nested n;
  n.value() = Inner(v, Eigen::Vector2d::Unit(i));
  n.derivatives().resize(2);
  for (int k = 0; k < 2; ++k) n.derivatives()(k) = Inner(k == i ? 1.0 : 0.0, Eigen::Vector2d::Zero());
  return n;
}

template <class F>
Derivs by_nested(const F& f, double x, double y) {
  const Nested r = f(nested_variable(x, 0), nested_variable(y, 1));
  Derivs d;
  d.value = r.value().value();
  for (int i = 0; i < 2; ++i) {
    d.gradient(i) = r.derivatives()(i).value();
    d.hessian.row(i) = r.derivatives()(i).derivatives().transpose();
  }
  return d;
}

/// Central differences of the double function: gradient O(h^2), Hessian O(h^2).
template <class F>
Derivs by_differences(const F& f, double x, double y) {
  const double h = 1e-4;
  const auto at = [&](double dx, double dy) { return f(x + dx, y + dy); };
  Derivs d;
  d.value = at(0, 0);
  d.gradient << (at(h, 0) - at(-h, 0)) / (2 * h), (at(0, h) - at(0, -h)) / (2 * h);
  d.hessian(0, 0) = (at(h, 0) - 2 * at(0, 0) + at(-h, 0)) / (h * h);
  d.hessian(1, 1) = (at(0, h) - 2 * at(0, 0) + at(0, -h)) / (h * h);
  d.hessian(0, 1) = d.hessian(1, 0) = (at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4 * h * h);
  return d;
}

void check_close(const Derivs& a, const Derivs& b, double tol, const std::string& what) {
  INFO(what << ": value " << a.value << " vs " << b.value << "\ngradient " << a.gradient.transpose() << " vs "
            << b.gradient.transpose() << "\nHessian\n" << a.hessian << "\nvs\n" << b.hessian);
  const double scale = 1.0 + std::abs(b.value) + b.gradient.cwiseAbs().maxCoeff() + b.hessian.cwiseAbs().maxCoeff();
  CHECK(std::abs(a.value - b.value) <= tol * scale);
  CHECK((a.gradient - b.gradient).cwiseAbs().maxCoeff() <= tol * scale);
  CHECK((a.hessian - b.hessian).cwiseAbs().maxCoeff() <= tol * scale);
}

/// u(x, y) = 0.3 + 0.5 x - 0.2 y + 0.4 x y: an argument with a full Hessian, so each
/// function's f'' and f' both show.
template <class S>
S argument(const S& x, const S& y) {
  return 0.3 + 0.5 * x - 0.2 * y + 0.4 * x * y;
}

// One elementary function applied to argument(x, y); `nested` when Eigen's AD has it.
struct Unary {
  std::string name;
  bool nested;
  std::function<D(const D&)> on_dual2;
  std::function<Nested(const Nested&)> on_nested;
  std::function<double(double)> on_double;
};

#define HROM_UNARY(fn, has_nested)                                                   \
  Unary {                                                                            \
    #fn, has_nested, [](const D& a) { using std::fn; return fn(a); },                 \
        [](const auto& a) -> Nested {                                                 \
          if constexpr (has_nested) { using std::fn; return fn(a); }                 \
          else return a;                                                             \
        },                                                                           \
        [](double a) { return std::fn(a); }                                          \
  }

}  // namespace

TEST_CASE("Dual2 elementary functions match central differences and Eigen's nested AD", "[math][dual2]") {
  const std::vector<Unary> unaries = {
      HROM_UNARY(sin, true),   HROM_UNARY(cos, true),   HROM_UNARY(tan, true),   HROM_UNARY(exp, true),
      HROM_UNARY(expm1, false), HROM_UNARY(log, true),  HROM_UNARY(log1p, false), HROM_UNARY(sqrt, true),
      HROM_UNARY(cbrt, false), HROM_UNARY(tanh, true),  HROM_UNARY(sinh, true),  HROM_UNARY(cosh, true),
      HROM_UNARY(atan, false),  HROM_UNARY(asin, true),  HROM_UNARY(acos, true),  HROM_UNARY(abs, false)};
  // Points where every argument lies inside every domain (0 < u < 1 for asin, log, sqrt).
  const std::vector<Eigen::Vector2d> points = {{0.2, 0.1}, {0.6, -0.3}, {-0.1, 0.5}};
  for (const Unary& f : unaries)
    for (const Eigen::Vector2d& p : points) {
      const double u = argument(p(0), p(1));
      REQUIRE(u > 0.0);
      REQUIRE(u < 1.0);
      const Derivs d2 = by_dual2([&](const D& x, const D& y) { return f.on_dual2(argument(x, y)); }, p(0), p(1));
      const Derivs fd = by_differences([&](double x, double y) { return f.on_double(argument(x, y)); }, p(0), p(1));
      check_close(d2, fd, 1e-6, f.name + " against central differences");
      if (f.nested) {
        const Derivs n = by_nested([&](const Nested& x, const Nested& y) { return f.on_nested(argument(x, y)); },
                                   p(0), p(1));
        check_close(d2, n, 1e-13, f.name + " against nested AD");
      }
    }
}

TEST_CASE("Dual2 arithmetic and two-argument functions match central differences", "[math][dual2]") {
  const auto all = [](const auto& x, const auto& y) {
    using std::atan2;
    using std::pow;
    using std::hypot;
    auto s = x * y + x / y - 2.0 / (x + 3.0) + (1.5 - x) * (y - 0.5);
    s += atan2(y, x) + atan2(x - 2.0, y + 0.1) + pow(x, 2.5) + pow(x, y) + hypot(x, y);
    s -= -y;
    s *= 0.7;
    s /= 1.3;
    return s;
  };
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.7, 1.1), Eigen::Vector2d(1.9, 0.4)}) {
    const Derivs d2 = by_dual2([&](const D& x, const D& y) { return all(x, y); }, p(0), p(1));
    const Derivs fd = by_differences([&](double x, double y) { return all(x, y); }, p(0), p(1));
    check_close(d2, fd, 1e-6, "arithmetic");
  }
  // Constants (built from doubles, no derivative storage) as either operand of every
  // operation, and as the start of a compound assignment.
  const auto mixed = [](const auto& x, const auto& y) {
    using S = std::decay_t<decltype(x)>;
    using std::atan2;
    using std::sin;
    S c(1.0);
    c += x;
    c -= S(0.5) * y;
    c *= S(2.0);
    S d(3.0);
    d -= x;
    d /= S(1.5);
    S e = S(4.0) / y + y / S(4.0) + S(0.7) - x + (x - S(0.2)) * S(3.0) + S(2.0) * x * y;
    e += atan2(S(0.3), x) + atan2(y, S(2.0)) + sin(S(0.4)) * x + S(2.0) * S(3.0);
    return c * d + e;
  };
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.7, 1.1), Eigen::Vector2d(1.9, 0.4)}) {
    const Derivs d2 = by_dual2([&](const D& x, const D& y) { return mixed(x, y); }, p(0), p(1));
    const Derivs fd = by_differences([&](double x, double y) { return mixed(x, y); }, p(0), p(1));
    check_close(d2, fd, 1e-6, "operations with constants");
  }
  const D k = sin(D(0.4)) * D(2.0) + D(1.0);
  CHECK_FALSE(k.has_derivatives());
  CHECK(k.packed_hessian() == nullptr);
  CHECK(k.gradient(1) == 0.0);
  CHECK(k.hessian(0, 1) == 0.0);
  CHECK(D{}.value() == 0.0);
  CHECK_FALSE(D{}.has_derivatives());

  // Compound assignment with Dual2 operands and value-based comparison.
  D a = D::variable(2.0, 0), b = D::variable(3.0, 1);
  D c = a;
  c *= b;
  c /= a;  // = b
  CHECK(c.value() == Approx(3.0));
  CHECK(c.gradient(1) == Approx(1.0));
  CHECK(std::abs(c.gradient(0)) < 1e-15);
  CHECK(std::abs(c.hessian(0, 1)) < 1e-15);
  CHECK(a < b);
  CHECK(b > 2.5);
  CHECK(1.0 <= a);
  CHECK(hrom::value(b) == 3.0);
}

TEST_CASE("Dual2 works inside Eigen matrix expressions mixed with doubles", "[math][dual2]") {
  using D3 = Dual2<3>;
  Eigen::Matrix<D3, 3, 1> v;
  for (int i = 0; i < 3; ++i) v(i) = D3::variable(0.5 + i, i);
  const Eigen::Matrix3d A = (Eigen::Matrix3d() << 1, 2, 0, -1, 3, 1, 0.5, 0, 2).finished();
  // q = v^T A v: gradient (A + A^T) v, Hessian A + A^T.
  const Eigen::Matrix<D3, 3, 1> Av = A.cast<D3>() * v;
  const D3 q = v.dot(Av);
  const Eigen::Vector3d vd(0.5, 1.5, 2.5);
  const Eigen::Vector3d grad = (A + A.transpose()) * vd;
  const Eigen::Matrix3d H = A + A.transpose();
  CHECK(q.value() == Approx(vd.dot(A * vd)));
  for (int i = 0; i < 3; ++i) {
    CHECK(q.gradient(i) == Approx(grad(i)));
    for (int j = 0; j < 3; ++j) CHECK(q.hessian(i, j) == Approx(H(i, j)).margin(1e-14));
  }
  const D3 n = v.norm();
  CHECK(n.value() == Approx(vd.norm()));
  CHECK(n.gradient(2) == Approx(vd(2) / vd.norm()));
}

TEST_CASE("point_weighted_hessian by Dual2 equals the nested-AD reference", "[math][dual2][collocation]") {
  namespace col = hrom::collocation;
  const auto fun = [](const auto& z, auto& out) {
    using std::cos;
    using std::exp;
    using std::sin;
    out(0) = sin(z(0)) * z(1) + z(2) * z(2) * z(5);
    out(1) = exp(0.3 * z(3)) / (1.0 + z(4) * z(4)) + cos(z(0) * z(5));
    out(2) = z(1) * z(2) * z(3) * z(4);
  };
  Eigen::Matrix<double, 6, 1> z;
  z << 0.3, -0.7, 1.1, 0.2, -0.4, 0.9;
  const Eigen::Vector3d w(0.8, -1.3, 0.45);
  Eigen::Matrix<double, 6, 6> H_dual2, H_nested;
  col::point_weighted_hessian<3, 6, col::SecondOrderAD::dual2>(fun, z, w, H_dual2);
  col::point_weighted_hessian<3, 6, col::SecondOrderAD::nested_forward>(fun, z, w, H_nested);
  CHECK((H_dual2 - H_nested).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((H_dual2 - H_dual2.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(H_dual2.cwiseAbs().maxCoeff() > 0.1);

  // A few inputs of a larger point (Dual2<kSubsetDirections>) against the full Hessian.
  Eigen::Matrix<double, 12, 1> big = Eigen::Matrix<double, 12, 1>::LinSpaced(12, -0.5, 0.6);
  const auto big_fun = [](const auto& x, auto& out) {
    using std::sin;
    out(0) = sin(x(2) * x(7)) + x(11) * x(2) * x(2);
    out(1) = x(7) / (2.0 + x(11));
  };
  const Eigen::Vector2d wb(1.7, -0.6);
  Eigen::Matrix<double, 12, 12> H_full, H_subset;
  col::point_weighted_hessian<2, 12>(big_fun, big, wb, H_full);
  col::point_weighted_hessian_subset<2, 12>(big_fun, big, wb, {11, 2, 7}, H_subset);
  CHECK((H_full - H_subset).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(H_full.cwiseAbs().maxCoeff() > 0.1);
}
