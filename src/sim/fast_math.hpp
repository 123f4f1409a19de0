#pragma once
/// exp, expm1 and tanh for double, inline, for the ground's friction
/// in the double fast path (fast_dynamics.hpp). The libm calls cost more than the
/// arithmetic around them there (one function call each, two per axis and foot, four
/// evaluations per RK4 step); these inline into the caller, so the compiler can
/// interleave and vectorize them.
///
/// Method (Cephes' exp): x = k ln2 + g with k = round(x / ln2), |g| <= ln2 / 2, ln2 in
/// two parts so that g is exact to round-off; expm1(g) = 2 P(g) / (Q(g) - P(g)) with
/// Cephes' (3, 3) Pade coefficients; 2^k built in the exponent bits.
///   exp(x)   = 2^k (1 + expm1(g))
///   expm1(x) = 2^k expm1(g) + (2^k - 1)   (2^k - 1 is exact for k >= -53: no cancellation)
///   tanh(x)  = sign(x) (-e) / (2 + e), e = expm1(-2 |x|), as one fraction (one division)
/// Small arguments, the common case in the friction (a foot that sticks slides at
/// |v| << eps, v_s), take a short Taylor polynomial instead, no reduction, no division:
///   exp(x)  for |x| <= 1/64: degree 7 (truncation |x|^8 / 8! < 1e-19 relative)
///   tanh(x) for |x| <= 1/8:  odd terms to x^15 (truncation < 3e-18 relative)
/// The decision is per argument, also in the two-lane forms, so these equal the scalar
/// functions bit for bit. Measured against long double references (tests/sim/test_fast_math.cpp): relative
/// error below 1e-15 (about 4.5 ulp) for exp on [-708, 709], expm1 on [-708, 709] and
/// tanh on all of R; the test states and checks that bound.
/// Arguments are clamped to [-708, 709] (exp(-708) = 3e-308 stands for anything
/// smaller, which no caller here can tell from zero); NaN is not supported.
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hrom::fast {

namespace detail {

/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer,
/// which then sits in the low mantissa bits.
inline constexpr double kRoundMagic = 6755399441055744.0;
inline constexpr double kLog2e = 1.4426950408889634073599;
inline constexpr double kLn2Hi = 0.693145751953125;  // few bits: k * kLn2Hi is exact
inline constexpr double kLn2Lo = 1.42860682030941723212e-6;

/// x = k ln2 + g: returns g and sets `scale` = 2^k, for x in [-708, 709] (then k is in
/// [-1022, 1023] and 2^k is a normal double).
inline double reduce(double x, double& scale) {
  const double t = x * kLog2e + kRoundMagic;
  const double k = t - kRoundMagic;
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  // The low 12 bits of t's mantissa are k mod 4096: (k + 1023) in the exponent field.
  bits = (bits + 1023u) << 52;
  std::memcpy(&scale, &bits, sizeof scale);
  return (x - k * kLn2Hi) - k * kLn2Lo;
}

/// Cephes' Pade form of exp on |g| <= ln2 / 2: expm1(g) = 2 P / (Q - P); sets P and Q - P.
inline void pade(double g, double& p, double& q_minus_p) {
  const double g2 = g * g;
  p = g * ((1.26177193074810590878e-4 * g2 + 3.02994407707441961300e-2) * g2 + 9.99999999999999999910e-1);
  const double q = ((3.00198505138664455042e-6 * g2 + 2.52448340349684104192e-3) * g2 +
                    2.27265548208155028766e-1) * g2 + 2.00000000000000000009e0;
  q_minus_p = q - p;
}

/// expm1(g) for |g| <= ln2 / 2: accurate relative to the result, also for tiny g.
inline double expm1_reduced(double g) {
  double p, qmp;
  pade(g, p, qmp);
  return 2.0 * p / qmp;
}

inline double clamp_arg(double x) { return x < -708.0 ? -708.0 : (x > 709.0 ? 709.0 : x); }

}  // namespace detail

namespace detail {

inline constexpr double kExpSmall = 1.0 / 64;  // |x| up to which exp is a polynomial
inline constexpr double kTanhSmall = 1.0 / 8;  // |x| up to which tanh is a polynomial

/// 1/n! for the exp polynomial and the Taylor coefficients of tanh x / x in x^2
/// (1, -1/3, 2/15, -17/315, 62/2835, -1382/155925, 21844/6081075, -929569/638512875).
inline constexpr double kE2 = 1.0 / 2, kE3 = 1.0 / 6, kE4 = 1.0 / 24, kE5 = 1.0 / 120, kE6 = 1.0 / 720,
                        kE7 = 1.0 / 5040;
inline constexpr double kT3 = -1.0 / 3, kT5 = 2.0 / 15, kT7 = -17.0 / 315, kT9 = 62.0 / 2835,
                        kT11 = -1382.0 / 155925, kT13 = 21844.0 / 6081075, kT15 = -929569.0 / 638512875;

inline double exp_small(double x) {
  return 1.0 + x * (1.0 + x * (kE2 + x * (kE3 + x * (kE4 + x * (kE5 + x * (kE6 + x * kE7))))));
}
inline double tanh_small(double x) {
  const double x2 = x * x;
  // copysign keeps tanh(-0) = -0 (x + x (x^2 y) is +0 there).
  return std::copysign(x + x * (x2 * (kT3 + x2 * (kT5 + x2 * (kT7 + x2 * (kT9 + x2 * (kT11 + x2 * (kT13 + x2 * kT15))))))), x);
}
inline double exp_kernel(double x) {
  double scale;
  const double g = reduce(clamp_arg(x), scale);
  return scale * (1.0 + expm1_reduced(g));
}
inline double tanh_kernel(double x) {
  const double a = x < 0.0 ? -x : x;
  double s;
  const double g = reduce(clamp_arg(-2.0 * a), s);
  // tanh(a) = -e / (2 + e) with e = expm1(-2 a) = s E + s - 1, E = expm1(g) = 2 P / (Q - P);
  // over the common denominator Q - P it is one division instead of two:
  //   tanh(a) = -(2 s P + (s - 1)(Q - P)) / ((s + 1)(Q - P) + 2 s P)
  // (for k = 0, s = 1: -P / Q). Both sums are well conditioned: s - 1 and s + 1 are exact
  // and of one sign, and |2 s P| <= 0.35 stays below the other term.
  double p, qmp;
  pade(g, p, qmp);
  const double sp2 = 2.0 * s * p;
  return std::copysign(-(sp2 + (s - 1.0) * qmp) / ((s + 1.0) * qmp + sp2), x);  // tanh(+-0) = +-0
}

}  // namespace detail

/// exp(x), relative error below 1e-15 for x in [-708, 709] (clamped outside).
inline double exp(double x) {
  return !(std::abs(x) > detail::kExpSmall) ? detail::exp_small(x) : detail::exp_kernel(x);
}

/// exp(x) - 1, relative error below 1e-15 for x in [-708, 709] (clamped outside).
inline double expm1(double x) {
  double scale;
  const double g = detail::reduce(detail::clamp_arg(x), scale);
  return scale * detail::expm1_reduced(g) + (scale - 1.0);
}

/// tanh(x), relative error below 1e-15 for every finite x.
inline double tanh(double x) {
  return !(std::abs(x) > detail::kTanhSmall) ? detail::tanh_small(x) : detail::tanh_kernel(x);
}

/// exp of two arguments at once (one SSE2 register where there is SSE2): the same
/// operations as exp(), so exactly (exp(x(0)), exp(x(1))).
inline Eigen::Array2d exp(const Eigen::Array2d& x);
/// tanh of two arguments at once: exactly (tanh(x(0)), tanh(x(1))).
inline Eigen::Array2d tanh(const Eigen::Array2d& x);

#if defined(__SSE2__)
namespace detail {
inline __m128d clamp_arg(__m128d x) { return _mm_min_pd(_mm_max_pd(x, _mm_set1_pd(-708.0)), _mm_set1_pd(709.0)); }
inline __m128d reduce(__m128d x, __m128d& scale) {
  const __m128d magic = _mm_set1_pd(kRoundMagic);
  const __m128d t = _mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(kLog2e)), magic);
  const __m128d k = _mm_sub_pd(t, magic);
  const __m128i bits = _mm_slli_epi64(_mm_add_epi64(_mm_castpd_si128(t), _mm_set1_epi64x(1023)), 52);
  scale = _mm_castsi128_pd(bits);
  return _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(k, _mm_set1_pd(kLn2Hi))), _mm_mul_pd(k, _mm_set1_pd(kLn2Lo)));
}
inline void pade(__m128d g, __m128d& p, __m128d& q_minus_p) {
  const __m128d g2 = _mm_mul_pd(g, g);
  p = _mm_add_pd(_mm_mul_pd(_mm_set1_pd(1.26177193074810590878e-4), g2), _mm_set1_pd(3.02994407707441961300e-2));
  p = _mm_mul_pd(g, _mm_add_pd(_mm_mul_pd(p, g2), _mm_set1_pd(9.99999999999999999910e-1)));
  __m128d q = _mm_add_pd(_mm_mul_pd(_mm_set1_pd(3.00198505138664455042e-6), g2), _mm_set1_pd(2.52448340349684104192e-3));
  q = _mm_add_pd(_mm_mul_pd(q, g2), _mm_set1_pd(2.27265548208155028766e-1));
  q = _mm_add_pd(_mm_mul_pd(q, g2), _mm_set1_pd(2.00000000000000000009e0));
  q_minus_p = _mm_sub_pd(q, p);
}
inline __m128d expm1_reduced(__m128d g) {
  __m128d p, qmp;
  pade(g, p, qmp);
  return _mm_div_pd(_mm_mul_pd(_mm_set1_pd(2.0), p), qmp);
}

/// Horner step c + x * y on registers.
inline __m128d horner(__m128d y, __m128d x, double c) { return _mm_add_pd(_mm_set1_pd(c), _mm_mul_pd(x, y)); }

/// All-ones in the lanes with |x| > limit; NaN counts as small, as in the scalar forms.
inline __m128d large_lanes(__m128d x, double limit) {
  return _mm_cmpgt_pd(_mm_andnot_pd(_mm_set1_pd(-0.0), x), _mm_set1_pd(limit));
}
/// Lane by lane: where `mask` is set a, else b.
inline __m128d blend(__m128d mask, __m128d a, __m128d b) {
  return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}

inline __m128d exp_small(__m128d x) {
  __m128d y = _mm_set1_pd(kE7);
  y = horner(y, x, kE6);
  y = horner(y, x, kE5);
  y = horner(y, x, kE4);
  y = horner(y, x, kE3);
  y = horner(y, x, kE2);
  y = horner(y, x, 1.0);
  return horner(y, x, 1.0);
}
inline __m128d tanh_small(__m128d x) {
  const __m128d x2 = _mm_mul_pd(x, x);
  __m128d y = _mm_set1_pd(kT15);
  y = horner(y, x2, kT13);
  y = horner(y, x2, kT11);
  y = horner(y, x2, kT9);
  y = horner(y, x2, kT7);
  y = horner(y, x2, kT5);
  y = horner(y, x2, kT3);
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d t = _mm_add_pd(x, _mm_mul_pd(x, _mm_mul_pd(x2, y)));
  return _mm_or_pd(_mm_andnot_pd(sign, t), _mm_and_pd(sign, x));
}
inline __m128d exp_kernel(__m128d x) {
  __m128d scale;
  const __m128d g = reduce(clamp_arg(x), scale);
  return _mm_mul_pd(scale, _mm_add_pd(_mm_set1_pd(1.0), expm1_reduced(g)));
}
inline __m128d tanh_kernel(__m128d x) {
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d a = _mm_andnot_pd(sign, x);
  __m128d s, p, qmp;
  const __m128d g = reduce(clamp_arg(_mm_mul_pd(_mm_set1_pd(-2.0), a)), s);
  pade(g, p, qmp);
  const __m128d one = _mm_set1_pd(1.0);
  const __m128d sp2 = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(2.0), s), p);
  const __m128d num = _mm_add_pd(sp2, _mm_mul_pd(_mm_sub_pd(s, one), qmp));
  const __m128d den = _mm_add_pd(_mm_mul_pd(_mm_add_pd(s, one), qmp), sp2);
  const __m128d t = _mm_div_pd(_mm_xor_pd(num, sign), den);
  return _mm_or_pd(_mm_andnot_pd(sign, t), _mm_and_pd(sign, x));
}
}  // namespace detail

inline Eigen::Array2d exp(const Eigen::Array2d& x2) {
  const __m128d x = _mm_loadu_pd(x2.data());
  __m128d y = detail::exp_small(x);
  const __m128d large = detail::large_lanes(x, detail::kExpSmall);
  if (_mm_movemask_pd(large)) y = detail::blend(large, detail::exp_kernel(x), y);
  Eigen::Array2d out;
  _mm_storeu_pd(out.data(), y);
  return out;
}

inline Eigen::Array2d tanh(const Eigen::Array2d& x2) {
  const __m128d x = _mm_loadu_pd(x2.data());
  __m128d y = detail::tanh_small(x);
  const __m128d large = detail::large_lanes(x, detail::kTanhSmall);
  if (_mm_movemask_pd(large)) y = detail::blend(large, detail::tanh_kernel(x), y);
  Eigen::Array2d out;
  _mm_storeu_pd(out.data(), y);
  return out;
}
#else
inline Eigen::Array2d exp(const Eigen::Array2d& x) { return Eigen::Array2d(exp(x(0)), exp(x(1))); }
inline Eigen::Array2d tanh(const Eigen::Array2d& x) { return Eigen::Array2d(tanh(x(0)), tanh(x(1))); }
#endif

}  // namespace hrom::fast
