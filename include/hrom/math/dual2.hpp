#pragma once
/// \file
/// Second-order forward-mode AD scalar: a value with its gradient and Hessian in N
/// directions, propagated through every operation by the chain rule.
///
/// It replaces Eigen's nested AutoDiffScalar (an AD scalar whose derivatives are AD
/// scalars) for the exact Hessians of the collocation. The nested type stores the
/// first derivatives twice, the Hessian in full and builds its results through two
/// levels of expression templates; Dual2 stores the lower triangle only and
/// computes each result in one loop, so it takes fewer flops per operation and far
/// less compile time. Every function is a plain overload found by argument-dependent
/// lookup, so templated code that writes `using std::sin; sin(x)` works unchanged.
///
/// Storage: the Hessian's lower triangle row by row, H(i, j) at i (i + 1) / 2 + j for
/// j <= i.
#include <Eigen/Core>
#include <cmath>
#include <ostream>

namespace hrom {

/// Value, gradient (N) and Hessian (N x N, lower triangle packed) of a scalar function
/// of N inputs at one point. A constant (built from a double) carries no derivative
/// storage that is read: operations with it cost what the double operation costs plus
/// one scaling, which matters because model code writes its constants as S(c).
template <int N>
class Dual2 {
  static_assert(N >= 1, "Dual2 needs at least one direction");

 public:
  static constexpr int kDirections = N;             ///< number of derivative directions
  static constexpr int kPacked = N * (N + 1) / 2;  ///< stored Hessian entries

  /// Uninitialized, like a double: `Dual2 x;` holds garbage, `Dual2()` and `Dual2{}` are
  /// zero. Eigen default-constructs every entry of its fixed-size temporaries, so a
  /// zeroing constructor would cost a large share of the Hessian's time.
  Dual2() = default;
  /// A constant: value c, zero derivatives. Implicit, so that doubles mix freely.
  Dual2(double c) : v_(c), active_(false) {}  // NOLINT(google-explicit-constructor)
  /// Copies read the derivative storage only when there are derivatives.
  ///@{
  Dual2(const Dual2& o) : v_(o.v_), active_(o.active_) {
    if (active_) copy_derivatives(o);
  }
  Dual2& operator=(const Dual2& o) {
    v_ = o.v_;
    active_ = o.active_;
    if (active_) copy_derivatives(o);
    return *this;
  }
  ///@}
  /// The i-th input: value x, gradient e_i, zero Hessian.
  static Dual2 variable(double x, int i) {
    Dual2 r(x);
    r.seed(i);
    return r;
  }
  /// Adds the unit vector e_i to the gradient (the value becomes input i).
  void seed(int i) {
    activate();
    g_[i] += 1.0;
  }

  /// The value.
  double value() const { return v_; }
  /// Whether any derivative may be nonzero (false for constants).
  bool has_derivatives() const { return active_; }
  /// Gradient entry i.
  double gradient(int i) const { return active_ ? g_[i] : 0.0; }
  /// Hessian entry (i, j), either order.
  double hessian(int i, int j) const {
    if (!active_) return 0.0;
    return i >= j ? h_[i * (i + 1) / 2 + j] : h_[j * (j + 1) / 2 + i];
  }
  /// The packed lower triangle (kPacked entries), or nullptr for a constant.
  const double* packed_hessian() const { return active_ ? h_ : nullptr; }

  /// Compound assignment.
  ///@{
  Dual2& operator+=(const Dual2& b) {
    v_ += b.v_;
    if (!b.active_) return *this;
    if (!active_) {
      copy_derivatives(b);
      active_ = true;
      return *this;
    }
    for (int i = 0; i < N; ++i) g_[i] += b.g_[i];
    for (int k = 0; k < kPacked; ++k) h_[k] += b.h_[k];
    return *this;
  }
  Dual2& operator-=(const Dual2& b) { return *this += -b; }
  Dual2& operator+=(double c) {
    v_ += c;
    return *this;
  }
  Dual2& operator-=(double c) {
    v_ -= c;
    return *this;
  }
  Dual2& operator*=(double c) {
    v_ *= c;
    if (active_) {
      for (int i = 0; i < N; ++i) g_[i] *= c;
      for (int k = 0; k < kPacked; ++k) h_[k] *= c;
    }
    return *this;
  }
  Dual2& operator/=(double c) { return *this *= 1.0 / c; }
  Dual2& operator*=(const Dual2& b) { return *this = *this * b; }
  Dual2& operator/=(const Dual2& b) { return *this = *this / b; }
  ///@}

  /// f(a) for a scalar function f with f = f0, f' = f1 and f'' = f2 at a's value:
  /// grad = f1 grad a, H = f1 H_a + f2 grad a grad a^T.
  friend Dual2 chain(const Dual2& a, double f0, double f1, double f2) {
    if (!a.active_) return Dual2(f0);
    Dual2 r;
    r.v_ = f0;
    r.active_ = true;
    for (int i = 0; i < N; ++i) r.g_[i] = f1 * a.g_[i];
    int k = 0;
    for (int i = 0; i < N; ++i) {
      const double ci = f2 * a.g_[i];
      for (int j = 0; j <= i; ++j, ++k) r.h_[k] = f1 * a.h_[k] + ci * a.g_[j];
    }
    return r;
  }
  /// f(a, b) with value f0, first partials fa, fb and second partials faa, fab, fbb.
  friend Dual2 chain(const Dual2& a, const Dual2& b, double f0, double fa, double fb, double faa,
                     double fab, double fbb) {
    if (!b.active_) return chain(a, f0, fa, faa);
    if (!a.active_) return chain(b, f0, fb, fbb);
    Dual2 r;
    r.v_ = f0;
    r.active_ = true;
    for (int i = 0; i < N; ++i) r.g_[i] = fa * a.g_[i] + fb * b.g_[i];
    int k = 0;
    for (int i = 0; i < N; ++i) {
      const double ai = faa * a.g_[i] + fab * b.g_[i], bi = fab * a.g_[i] + fbb * b.g_[i];
      for (int j = 0; j <= i; ++j, ++k) r.h_[k] = fa * a.h_[k] + fb * b.h_[k] + ai * a.g_[j] + bi * b.g_[j];
    }
    return r;
  }

  /// Arithmetic.
  ///@{
  friend Dual2 operator+(const Dual2& a) { return a; }
  friend Dual2 operator-(const Dual2& a) {
    if (!a.active_) return Dual2(-a.v_);
    Dual2 r;
    r.v_ = -a.v_;
    r.active_ = true;
    for (int i = 0; i < N; ++i) r.g_[i] = -a.g_[i];
    for (int k = 0; k < kPacked; ++k) r.h_[k] = -a.h_[k];
    return r;
  }
  friend Dual2 operator+(Dual2 a, const Dual2& b) { return a += b; }
  friend Dual2 operator-(Dual2 a, const Dual2& b) {
    if (!b.active_) return a -= b.v_;
    if (!a.active_) {
      Dual2 r = -b;
      r.v_ += a.v_;
      return r;
    }
    a.v_ -= b.v_;
    for (int i = 0; i < N; ++i) a.g_[i] -= b.g_[i];
    for (int k = 0; k < kPacked; ++k) a.h_[k] -= b.h_[k];
    return a;
  }
  friend Dual2 operator+(Dual2 a, double c) { return a += c; }
  friend Dual2 operator+(double c, Dual2 a) { return a += c; }
  friend Dual2 operator-(Dual2 a, double c) { return a -= c; }
  friend Dual2 operator-(double c, const Dual2& a) {
    Dual2 r = -a;
    r.v_ += c;
    return r;
  }
  friend Dual2 operator*(Dual2 a, double c) { return a *= c; }
  friend Dual2 operator*(double c, Dual2 a) { return a *= c; }
  friend Dual2 operator/(Dual2 a, double c) { return a /= c; }
  friend Dual2 operator*(const Dual2& a, const Dual2& b) {
    if (!b.active_) return a * b.v_;
    if (!a.active_) return b * a.v_;
    Dual2 r;
    r.v_ = a.v_ * b.v_;
    r.active_ = true;
    for (int i = 0; i < N; ++i) r.g_[i] = b.v_ * a.g_[i] + a.v_ * b.g_[i];
    int k = 0;
    for (int i = 0; i < N; ++i) {
      const double ai = a.g_[i], bi = b.g_[i];
      for (int j = 0; j <= i; ++j, ++k) r.h_[k] = b.v_ * a.h_[k] + a.v_ * b.h_[k] + ai * b.g_[j] + bi * a.g_[j];
    }
    return r;
  }
  friend Dual2 operator/(const Dual2& a, const Dual2& b) {
    const double inv = 1.0 / b.v_, q = a.v_ * inv;
    return chain(a, b, q, inv, -q * inv, 0.0, -inv * inv, 2.0 * q * inv * inv);
  }
  friend Dual2 operator/(double c, const Dual2& b) {
    const double inv = 1.0 / b.v_, q = c * inv;
    return chain(b, q, -q * inv, 2.0 * q * inv * inv);
  }
  ///@}

  /// Comparisons act on the values (branches must not depend on derivatives).
  ///@{
  friend bool operator<(const Dual2& a, const Dual2& b) { return a.v_ < b.v_; }
  friend bool operator>(const Dual2& a, const Dual2& b) { return a.v_ > b.v_; }
  friend bool operator<=(const Dual2& a, const Dual2& b) { return a.v_ <= b.v_; }
  friend bool operator>=(const Dual2& a, const Dual2& b) { return a.v_ >= b.v_; }
  friend bool operator==(const Dual2& a, const Dual2& b) { return a.v_ == b.v_; }
  friend bool operator!=(const Dual2& a, const Dual2& b) { return a.v_ != b.v_; }
  friend bool operator<(const Dual2& a, double b) { return a.v_ < b; }
  friend bool operator>(const Dual2& a, double b) { return a.v_ > b; }
  friend bool operator<=(const Dual2& a, double b) { return a.v_ <= b; }
  friend bool operator>=(const Dual2& a, double b) { return a.v_ >= b; }
  friend bool operator==(const Dual2& a, double b) { return a.v_ == b; }
  friend bool operator!=(const Dual2& a, double b) { return a.v_ != b; }
  friend bool operator<(double a, const Dual2& b) { return a < b.v_; }
  friend bool operator>(double a, const Dual2& b) { return a > b.v_; }
  friend bool operator<=(double a, const Dual2& b) { return a <= b.v_; }
  friend bool operator>=(double a, const Dual2& b) { return a >= b.v_; }
  friend bool operator==(double a, const Dual2& b) { return a == b.v_; }
  friend bool operator!=(double a, const Dual2& b) { return a != b.v_; }
  ///@}

  /// Prints the value only.
  friend std::ostream& operator<<(std::ostream& os, const Dual2& a) { return os << a.v_; }

 private:
  // Called only when o.active_, so o's storage is written; at -O1 (the sanitizer build)
  // GCC inlines the copy of a constant without following the flag and warns.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  void copy_derivatives(const Dual2& o) {
    for (int i = 0; i < N; ++i) g_[i] = o.g_[i];
    for (int k = 0; k < kPacked; ++k) h_[k] = o.h_[k];
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  void activate() {
    if (active_) return;
    for (double& x : g_) x = 0.0;
    for (double& x : h_) x = 0.0;
    active_ = true;
  }

  double v_;          // value
  double g_[N];       // gradient (read only when active_)
  double h_[kPacked]; // Hessian, lower triangle packed by rows (read only when active_)
  bool active_;       // false: a constant, g_ and h_ are not read
};

/// The plain value of a Dual2 (for branches).
template <int N>
inline double value(const Dual2<N>& s) { return s.value(); }

/// Elementary functions, each as chain(a, f, f', f'').
///@{
template <int N> Dual2<N> sin(const Dual2<N>& a) {
  const double s = std::sin(a.value()), c = std::cos(a.value());
  return chain(a, s, c, -s);
}
template <int N> Dual2<N> cos(const Dual2<N>& a) {
  const double s = std::sin(a.value()), c = std::cos(a.value());
  return chain(a, c, -s, -c);
}
template <int N> Dual2<N> tan(const Dual2<N>& a) {
  const double t = std::tan(a.value()), d = 1.0 + t * t;
  return chain(a, t, d, 2.0 * t * d);
}
template <int N> Dual2<N> exp(const Dual2<N>& a) {
  const double e = std::exp(a.value());
  return chain(a, e, e, e);
}
template <int N> Dual2<N> expm1(const Dual2<N>& a) {
  const double e = std::exp(a.value());
  return chain(a, std::expm1(a.value()), e, e);
}
template <int N> Dual2<N> log(const Dual2<N>& a) {
  const double inv = 1.0 / a.value();
  return chain(a, std::log(a.value()), inv, -inv * inv);
}
template <int N> Dual2<N> log1p(const Dual2<N>& a) {
  const double inv = 1.0 / (1.0 + a.value());
  return chain(a, std::log1p(a.value()), inv, -inv * inv);
}
template <int N> Dual2<N> sqrt(const Dual2<N>& a) {
  const double s = std::sqrt(a.value()), d = 0.5 / s;
  return chain(a, s, d, -d / (2.0 * a.value()));
}
template <int N> Dual2<N> cbrt(const Dual2<N>& a) {
  const double c = std::cbrt(a.value()), d = 1.0 / (3.0 * c * c);
  return chain(a, c, d, -2.0 * d / (3.0 * a.value()));
}
template <int N> Dual2<N> pow(const Dual2<N>& a, double p) {
  const double f = std::pow(a.value(), p), d = p * std::pow(a.value(), p - 1.0);
  return chain(a, f, d, p * (p - 1.0) * std::pow(a.value(), p - 2.0));
}
template <int N> Dual2<N> pow(const Dual2<N>& a, const Dual2<N>& b) { return exp(b * log(a)); }
template <int N> Dual2<N> tanh(const Dual2<N>& a) {
  const double t = std::tanh(a.value()), d = 1.0 - t * t;
  return chain(a, t, d, -2.0 * t * d);
}
template <int N> Dual2<N> sinh(const Dual2<N>& a) {
  const double s = std::sinh(a.value()), c = std::cosh(a.value());
  return chain(a, s, c, s);
}
template <int N> Dual2<N> cosh(const Dual2<N>& a) {
  const double s = std::sinh(a.value()), c = std::cosh(a.value());
  return chain(a, c, s, c);
}
template <int N> Dual2<N> atan(const Dual2<N>& a) {
  const double d = 1.0 / (1.0 + a.value() * a.value());
  return chain(a, std::atan(a.value()), d, -2.0 * a.value() * d * d);
}
template <int N> Dual2<N> asin(const Dual2<N>& a) {
  const double d = 1.0 / std::sqrt(1.0 - a.value() * a.value());
  return chain(a, std::asin(a.value()), d, a.value() * d * d * d);
}
template <int N> Dual2<N> acos(const Dual2<N>& a) {
  const double d = 1.0 / std::sqrt(1.0 - a.value() * a.value());
  return chain(a, std::acos(a.value()), -d, -a.value() * d * d * d);
}
template <int N> Dual2<N> abs(const Dual2<N>& a) { return a.value() < 0.0 ? -a : a; }
template <int N> Dual2<N> fabs(const Dual2<N>& a) { return abs(a); }
template <int N> Dual2<N> abs2(const Dual2<N>& a) { return a * a; }
///@}
/// atan2(y, x) with its partials in y and x.
template <int N> Dual2<N> atan2(const Dual2<N>& y, const Dual2<N>& x) {
  const double r2 = x.value() * x.value() + y.value() * y.value(), inv = 1.0 / r2, inv2 = inv * inv;
  return chain(y, x, std::atan2(y.value(), x.value()), x.value() * inv, -y.value() * inv, -2.0 * x.value() * y.value() * inv2,
               (y.value() * y.value() - x.value() * x.value()) * inv2, 2.0 * x.value() * y.value() * inv2);
}
/// sqrt(a^2 + b^2).
template <int N> Dual2<N> hypot(const Dual2<N>& a, const Dual2<N>& b) { return sqrt(a * a + b * b); }
/// Piecewise-constant functions: zero derivatives.
///@{
template <int N> Dual2<N> floor(const Dual2<N>& a) { return Dual2<N>(std::floor(a.value())); }
template <int N> Dual2<N> ceil(const Dual2<N>& a) { return Dual2<N>(std::ceil(a.value())); }
///@}
/// Classification of the value.
///@{
template <int N> bool isfinite(const Dual2<N>& a) { return std::isfinite(a.value()); }
template <int N> bool isnan(const Dual2<N>& a) { return std::isnan(a.value()); }
template <int N> bool isinf(const Dual2<N>& a) { return std::isinf(a.value()); }
///@}

}  // namespace hrom

namespace Eigen {
/// Dual2 as an Eigen scalar: matrices of it, and products with double matrices.
template <int N>
struct NumTraits<hrom::Dual2<N>> : NumTraits<double> {
  using Real = hrom::Dual2<N>;        ///< real type
  using NonInteger = hrom::Dual2<N>;  ///< non-integer type
  using Nested = hrom::Dual2<N>;      ///< how expressions hold it
  using Literal = double;             ///< literal type
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1 + N + N * (N + 1) / 2,
    MulCost = 1 + 3 * N + 2 * N * (N + 1)
  };
  /// Constants of double, as Dual2 constants.
  ///@{
  static Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<double>::highest()); }
  static Real lowest() { return Real(NumTraits<double>::lowest()); }
  static Real infinity() { return Real(NumTraits<double>::infinity()); }
  static Real quiet_NaN() { return Real(NumTraits<double>::quiet_NaN()); }
  ///@}
};
/// Dual2 (left) and double (right) combine into Dual2.
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<hrom::Dual2<N>, double, BinaryOp> {
  using ReturnType = hrom::Dual2<N>;  ///< result type
};
/// double (left) and Dual2 (right) combine into Dual2.
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, hrom::Dual2<N>, BinaryOp> {
  using ReturnType = hrom::Dual2<N>;  ///< result type
};
}  // namespace Eigen
