#pragma once
/// @file dw_ball.hpp
/// Double-word balls: a real x known to lie within r of the double word
/// v = hi + lo (|lo| <= ulp(hi) / 2), about 106 bits with a rigorous radius.
/// The printed approximations' second stage (area.cpp): vertices, areas and
/// meeting points computed from the exact data in these balls, then rounded
/// faithfully when the ball shows that the rounding is faithful
/// (`faithful_double`).  Unlike double_word.hpp's filter (one error count for
/// a sign) a ball carries its own radius through +, -, *, / and sqrt.
///
/// The bounds (docs/math.md section 8b), u = 2^-53, every operation in
/// rounding to nearest (nearest_rounding; the double-word algorithms'
/// proofs need it), each radius computed in rounding to nearest and
/// enlarged by a factor that covers its own roundings, plus 2^-1060 for
/// underflow (each subnormal rounding errs by 2^-1075 at most):
///  - a + b: AccurateDWPlusDW errs by 3u^2 / (1 - 4u) |v_a + v_b| <
///    2^-103 (|hi_a| + |hi_b|), so r = (r_a + r_b + 2^-103 (|hi_a| +
///    |hi_b|)) (1 + 2^-50);
///  - a b: |x y - v_a v_b| <= (|v_a| + r_a) r_b + |v_b| r_a, DWTimesDW3 errs
///    by 5u^2 |v_a v_b| < 2^-102 |hi_a hi_b|, so r = ((|hi_a| + r_a) r_b +
///    |hi_b| r_a + 2^-102 |hi_a hi_b|) (1 + 2^-49);
///  - a / b (r_b <= 2^-10 |hi_b|): q = RN(hi_a / hi_b), the remainder
///    R = a - b q as a ball, q2 = RN(hi_R / hi_b), value q + q2 (TwoSum,
///    exact); x / y - q = R / y, and |R / y - q2| <= (r_R + |q2| (1 +
///    2^-51) r_b) / (|hi_b| - r_b)(1 - 2^-49) + 2^-51 |q2|;
///  - sqrt(a) (hi_a > 0, r_a <= hi_a / 4): s = RN(sqrt(hi_a)), one Newton
///    step in double words, c = RN(RN(RN(hi_a - s^2) + lo_a) / 2s), value
///    s + c (TwoSum), which is within 5.2 u^2 s of sqrt(v_a); and
///    |sqrt(x) - sqrt(v_a)| <= r_a / sqrt(v_a) <= (1 + 2^-51) r_a / s.
/// Exact zeros stay exact (a product with an exact zero, a sum with one),
/// so structural zeros (a planar grasp's z) print as 0.
///
/// Exactness: every ball encloses the real it stands for (tests/
/// test_dw_ball.cpp checks it against rationals, the caller in every
/// rounding mode); overflow gives a non-finite ball, which decides nothing.

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "exact/double_word.hpp"

namespace concur::detail {

struct dw_ball {
  double hi = 0, lo = 0, r = 0;
  bool exact_zero() const { return hi == 0 && lo == 0 && r == 0; }
  bool finite() const { return std::isfinite(hi) && std::isfinite(lo) && std::isfinite(r); }
};

namespace dw_ball_detail {
constexpr double underflow = 0x1p-1060;
}  // namespace dw_ball_detail

/// An exact double as a ball (radius 0).
[[gnu::always_inline]] inline dw_ball dw_exact(double d) { return {d, 0, 0}; }

[[gnu::always_inline]] inline dw_ball operator-(const dw_ball& a) { return {-a.hi, -a.lo, a.r}; }

[[gnu::always_inline]] inline dw_ball operator+(const dw_ball& a, const dw_ball& b) {
  if (a.exact_zero()) return b;
  if (b.exact_zero()) return a;
  dw_ball z;
  double_word_detail::plus(a.hi, a.lo, b.hi, b.lo, z.hi, z.lo);
  z.r = (a.r + b.r + 0x1p-103 * (std::fabs(a.hi) + std::fabs(b.hi))) * (1 + 0x1p-50) + dw_ball_detail::underflow;
  return z;
}
[[gnu::always_inline]] inline dw_ball operator-(const dw_ball& a, const dw_ball& b) { return a + (-b); }

[[gnu::always_inline]] inline dw_ball operator*(const dw_ball& a, const dw_ball& b) {
  if (a.exact_zero() || b.exact_zero()) return {};
  dw_ball z;
  double_word_detail::times(a.hi, a.lo, b.hi, b.lo, z.hi, z.lo);
  const double ah = std::fabs(a.hi), bh = std::fabs(b.hi);
  z.r = ((ah + a.r) * b.r + bh * a.r + 0x1p-102 * (ah * bh)) * (1 + 0x1p-49) + dw_ball_detail::underflow;
  return z;
}

/// A ball that decides nothing (NaN radius).
inline dw_ball dw_unknown() { return {0, 0, NAN}; }

inline dw_ball operator/(const dw_ball& a, const dw_ball& b) {
  const double bh = std::fabs(b.hi);
  if (!(bh > 0 && b.r <= 0x1p-10 * bh) || !b.finite()) return dw_unknown();  // b not clearly away from 0
  if (a.exact_zero()) return {};
  const double q = a.hi / b.hi;
  const dw_ball rem = a - b * dw_exact(q);
  const double q2 = rem.hi / b.hi;
  dw_ball z;
  double_word_detail::two_sum(q, q2, z.hi, z.lo);
  const double aq2 = std::fabs(q2);
  const double den = (bh - b.r) * (1 - 0x1p-49);
  z.r = ((rem.r + aq2 * (1 + 0x1p-51) * b.r) / den + 0x1p-51 * aq2) * (1 + 0x1p-49) + dw_ball_detail::underflow;
  return z;
}

/// sqrt of a ball clearly positive (hi > 0, r <= hi / 4) within [2^-900, 2^900].
inline dw_ball sqrt(const dw_ball& a) {
  if (!(a.hi >= 0x1p-900 && a.hi <= 0x1p900) || !(a.r <= 0.25 * a.hi) || !a.finite()) return dw_unknown();
  const double s = std::sqrt(a.hi);
  const double t = std::fma(-s, s, a.hi);
  const double c = (t + a.lo) / (2 * s);
  dw_ball z;
  double_word_detail::two_sum(s, c, z.hi, z.lo);
  z.r = (a.r / s + 0x1p-102 * s) * (1 + 0x1p-49) + dw_ball_detail::underflow;
  return z;
}

namespace dw_ball_detail {
/// 2^e for |e| <= 1022, built from its bits.
inline double power_of_two(long e) {
  const std::uint64_t bits = static_cast<std::uint64_t>(e + 1023) << 52;
  double out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}
}  // namespace dw_ball_detail

/// x 2^e as a ball (|e| <= 2000): each part times two powers of two, exact
/// unless a result leaves the normal range; an underflowing one errs by at
/// most 2^-1075 per product, which the added 2^-1060 covers, and an
/// overflowing one is not finite.
[[gnu::always_inline]] inline dw_ball dw_times_power_of_two(const dw_ball& a, long e) {
  if (a.exact_zero()) return a;
  const long e1 = e / 2, e2 = e - e1;
  const double p1 = dw_ball_detail::power_of_two(e1), p2 = dw_ball_detail::power_of_two(e2);
  return {a.hi * p1 * p2, a.lo * p1 * p2, a.r * p1 * p2 + dw_ball_detail::underflow};
}

/// The balls' hot functions are compiled twice, with and without the FMA
/// instruction (chosen when the program loads): without it every std::fma
/// is a call into libm.  A fused multiply-add rounds once instead of twice,
/// which the bounds above allow (each counts at most one rounding per
/// operation).  Not under ThreadSanitizer: its runtime is not up yet when
/// the loader runs the (instrumented) resolver that picks the copy.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_THREAD__)
#define CONCUR_DW_HOT __attribute__((target_clones("fma", "default")))
#else
#define CONCUR_DW_HOT
#endif

/// The sign the ball proves: +1 or -1 when it excludes 0, 0 when it is an
/// exact zero, else none (0 returned with `known` false).
inline int dw_sign(const dw_ball& a, bool& known) {
  known = false;
  if (!a.finite()) return 0;
  if (a.exact_zero()) {
    known = true;
    return 0;
  }
  // |v| >= |hi| (1 - 2^-53) > RN(|hi| (1 - 2^-52)) for a normalised word
  // (in the normal range: a power-of-two scaling into the subnormals may
  // leave |lo| above half an ulp of hi).
  if (std::fabs(a.hi) >= 0x1p-1021 && std::fabs(a.hi) * (1 - 0x1p-52) > a.r) {
    known = true;
    return a.hi > 0 ? 1 : -1;
  }
  return 0;
}

namespace dw_ball_detail {
/// The distance from a finite double c != 0 to the nearer of its two
/// neighbours (an exact difference: Sterbenz), from c's bits.
inline double gap_to_neighbours(double c) {
  const double a = std::fabs(c);
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof a);
  double below, above;
  const std::uint64_t b = bits - 1, t = bits + 1;
  std::memcpy(&below, &b, sizeof below);
  std::memcpy(&above, &t, sizeof above);
  return std::fmin(a - below, above - a);
}
}  // namespace dw_ball_detail

namespace dw_ball_detail {
/// c = hi when every real of the ball lies strictly within `reach` times the
/// nearer neighbour's distance g of c (reach 1 or 1/2: reach g is then
/// exact, g being a power of two above 2^-1073): the real lies within
/// |lo| + r of c, so r < reach g - |lo| suffices (that difference rounded at
/// most 2^-53 up, which the factor takes back).  Exact zeros give 0;
/// nothing outside [2^-1021, DBL_MAX / 2] in magnitude.
inline std::optional<double> hi_if_within(const dw_ball& a, double reach) {
  if (!a.finite()) return std::nullopt;
  if (a.exact_zero()) return 0.0;
  const double c = a.hi, m = std::fabs(c);
  if (!(m >= 0x1p-1021 && m <= DBL_MAX / 2)) return std::nullopt;
  const double g = reach * gap_to_neighbours(c);
  if (a.r < (g - std::fabs(a.lo)) * (1 - 0x1p-52)) return c;
  return std::nullopt;
}
}  // namespace dw_ball_detail

/// A faithful rounding of the ball's real, when the ball shows one: the
/// double c = hi, when the real lies strictly between c's neighbours (so c
/// is one of the two doubles around it: within one ulp).  Exact zeros give
/// 0.  Nothing outside [2^-1021, DBL_MAX / 2] in magnitude (the caller's
/// next stage handles the range's ends).
inline std::optional<double> faithful_double(const dw_ball& a) { return dw_ball_detail::hi_if_within(a, 1); }

/// The real's nearest double, when the ball shows it: c = hi, when the
/// whole ball lies strictly inside c's rounding interval (the reals within
/// half the nearer neighbour's distance of c), so that every real of the
/// ball rounds to c in rounding to nearest.  Exact zeros give 0.  Nothing
/// outside [2^-1021, DBL_MAX / 2] in magnitude.
inline std::optional<double> round_to_nearest(const dw_ball& a) { return dw_ball_detail::hi_if_within(a, 0.5); }

/// b 2^e: a ball at its own scale (an integer's, or a ratio of them).
struct scaled_ball {
  dw_ball b;
  long e = 0;
};

inline scaled_ball operator*(const scaled_ball& x, const scaled_ball& y) { return {x.b * y.b, x.e + y.e}; }
inline scaled_ball operator/(const scaled_ball& x, const scaled_ball& y) { return {x.b / y.b, x.e - y.e}; }
/// sqrt of b 2^e (b clearly positive): the exponent made even first
/// (doubling is exact).
inline scaled_ball sqrt(const scaled_ball& x) {
  if (x.e % 2 == 0) return {sqrt(x.b), x.e / 2};
  return {sqrt(x.b * dw_exact(2)), (x.e - 1) / 2};
}

/// Vectors of balls in space.
using bvec3 = std::array<dw_ball, 3>;
[[gnu::always_inline]] inline bvec3 sub3(const bvec3& a, const bvec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
[[gnu::always_inline]] inline bvec3 cross3(const bvec3& a, const bvec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
[[gnu::always_inline]] inline dw_ball dot3(const bvec3& a, const bvec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// The constants of the ball type, for frame.hpp's generic code.
inline dw_ball zero_like(const dw_ball&) { return {}; }
inline dw_ball one_like(const dw_ball&) { return {1, 0, 0}; }

}  // namespace concur::detail
