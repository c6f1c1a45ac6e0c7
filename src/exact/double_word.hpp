#pragma once
/// @file double_word.hpp
/// The second stage of every sign: the filter of field.hpp (`filtered`) in
/// double-word arithmetic, a value carried as the unevaluated sum hi + lo of
/// two doubles (about 106 bits), with the same kind of error count.  It runs
/// when the double filter and the double interval prove nothing, before the
/// exact arithmetic over Q(sqrt D1, sqrt D2, sqrt D3) (sign_oracle).
///
/// The operations are those of Joldes, Muller and Popescu, "Tight and
/// rigorous error bounds for basic building blocks of double-word
/// arithmetic", ACM TOMS 44(2), 2017: AccurateDWPlusDW (their Algorithm 6,
/// relative error below 3u^2 / (1 - 4u)) and DWTimesDW3 (Algorithm 12, with
/// an FMA, relative error below 5u^2), u = 2^-53.  Their proofs need rounding
/// to nearest: every operation here must run in that mode
/// (nearest_rounding).
///
/// The bound (docs/math.md section 3, stage 3), in the notation of
/// `filtered`: each input is a double word x~ with a magnitude m, an error
/// count e and a degree 1, |x - x~| <= e 2^-102 m, |x~| <= m, |x| <= m,
/// and m = 0 or m >= 2^-60 (an exact double counts e = 0; an input known
/// within 2^-96 m counts e = 64, one known better fewer, ladder.cpp); a sum
/// counts max(e_a, e_b) + 1 and degree max(d_a, d_b), a product
/// e_a + e_b + 1 and d_a + d_b, the constants 0 and 1 count 0.  One
/// operation errs by at most 2^-103 of its exact result plus 2^-1066 for
/// underflow (each of its at most six roundings adds 2^-1075 at most when
/// its result is subnormal), which is at most 2^-102 F for the magnitude
/// expression F of a non-zero node, F >= 2^-900 when d <= 15.  By
/// induction, with t(e) = (1 + 2^-102)^e - 1 >= e 2^-102 (the inputs'):
///   |v - x| <= t(e) F,  |v| <= (1 + t(e)) F,  m >= F (1 - 2^-53)^e
/// (sum: t_max + 2^-102 (1 + t_max) = t(max + 1); product:
/// (1 + t_a)(1 + t_b)(1 + 2^-102) - 1 = t(e_a + e_b + 1)).  For e <= 1000,
/// t(e) <= e 2^-102 (1 + 2^-92) and (1 - 2^-53)^-(e + 1) < 1 + 2^-42, so
/// |hi| > B m with B = RN(e 2^-102 (1 + 2^-38)), the product rounded to
/// nearest (together at least e 2^-102 (1 + 2^-39) m), proves
/// sign(x) = sign(hi) (|hi + lo| >= |hi| (1 - 2^-53)), and m = 0 with
/// d <= 15 proves x = 0 (no product of magnitudes >= 2^-60 underflows).
/// m >= 2^900 (or inf, NaN), e > 1000 or d > 15 decides nothing: no
/// operation overflows below it.
///
/// Exactness: every sign it claims is the exact sign of the real expression
/// (tests/test_double_word.cpp checks it against rationals, the caller in
/// every rounding mode).

#include <cmath>

#include "exact/rounding.hpp"
#include "exact/sign.hpp"

namespace concur::detail {

/// A double word hi + lo (|lo| <= ulp(hi) / 2), with the magnitude m and the
/// error count e of the bound above.
struct double_word {
  double hi = 0, lo = 0, m = 0;
  int e = 0;
  int d = 1;  ///< a bound on the degree (1 for an input; overcounting is safe)
};

namespace double_word_detail {
/// s + t = a + b exactly (Knuth's TwoSum; rounding to nearest).
[[gnu::always_inline]] inline void two_sum(double a, double b, double& s, double& t) {
  s = a + b;
  const double a1 = s - b, b1 = s - a1;
  t = (a - a1) + (b - b1);
}
/// s + t = a + b exactly when |a| >= |b| (Dekker's Fast2Sum).
[[gnu::always_inline]] inline void fast_two_sum(double a, double b, double& s, double& t) {
  s = a + b;
  t = b - (s - a);
}
}  // namespace double_word_detail

namespace double_word_detail {
/// AccurateDWPlusDW (JMP Algorithm 6): zh + zl = (ah + al) + (bh + bl) within
/// 3u^2 / (1 - 4u) relatively, for double words a and b.
[[gnu::always_inline]] inline void plus(double ah, double al, double bh, double bl, double& zh, double& zl) {
  double sh, sl, th, tl, vh, vl;
  two_sum(ah, bh, sh, sl);
  two_sum(al, bl, th, tl);
  const double c = sl + th;
  fast_two_sum(sh, c, vh, vl);
  const double w = tl + vl;
  fast_two_sum(vh, w, zh, zl);
}
/// DWTimesDW3 (JMP Algorithm 12): zh + zl = (ah + al)(bh + bl) within 5u^2
/// relatively.
[[gnu::always_inline]] inline void times(double ah, double al, double bh, double bl, double& zh, double& zl) {
  const double ch = ah * bh;
  const double cl1 = std::fma(ah, bh, -ch);  // ch + cl1 = ah bh exactly
  const double tl0 = al * bl;
  const double tl1 = std::fma(ah, bl, tl0);
  const double cl2 = std::fma(al, bh, tl1);
  const double cl3 = cl1 + cl2;
  fast_two_sum(ch, cl3, zh, zl);
}
}  // namespace double_word_detail

inline double_word operator+(const double_word& a, const double_word& b) {
  double zh, zl;
  double_word_detail::plus(a.hi, a.lo, b.hi, b.lo, zh, zl);
  return {zh, zl, a.m + b.m, (a.e > b.e ? a.e : b.e) + 1, a.d > b.d ? a.d : b.d};
}
inline double_word operator-(const double_word& a) { return {-a.hi, -a.lo, a.m, a.e, a.d}; }
inline double_word operator-(const double_word& a, const double_word& b) { return a + (-b); }
inline double_word operator*(const double_word& a, const double_word& b) {
  double zh, zl;
  double_word_detail::times(a.hi, a.lo, b.hi, b.lo, zh, zl);
  return {zh, zl, a.m * b.m, a.e + b.e + 1, a.d + b.d};
}

/// The sign the bound proves (-1, 0, +1), or none.  Rounding to nearest.
inline uncertain_sign double_word_sign(const double_word& x) {
  if (!(x.m < 0x1p900) || x.e > 1000 || x.d > 15) return uncertain_sign::indeterminate();
  const double bound = x.m * (static_cast<double>(x.e) * 0x1p-102 * (1 + 0x1p-38));
  if (x.hi > bound) return uncertain_sign(1);
  if (x.hi < -bound) return uncertain_sign(-1);
  if (x.m == 0) return uncertain_sign(0);
  return uncertain_sign::indeterminate();
}

/// An exact double d as an input (e = 0: no error); `ok` is cleared when d
/// is not finite.  Magnitudes below 2^-60 are raised to it (m only bounds).
inline double_word double_word_exact(double d, bool& ok) {
  if (!std::isfinite(d)) {
    ok = false;
    return {};
  }
  if (d == 0) return {};
  return {d, 0, std::fmax(std::fabs(d), 0x1p-60), 0, 1};
}

/// The input h + l of a real known within `err` of it (err >= 0, rounded
/// up; |l| <= ulp(h) / 2): m = max(|h| (1 + 2^-52), 2^-60) rounded up and
/// e = ceil(err 2^102 / m), the quotient rounded to nearest and enlarged by
/// 2^-50 (so e 2^-102 m >= err; at most 65; at least 1 when err > 0, as
/// the quotient may underflow), when err <= 2^-96 m; otherwise m also
/// takes 2^97 err and e = 64 (err <= 2^-97 m).  Either way |h + l| <= m and
/// |x| <= |h| (1 + 2^-53) + err <= m.  A word below 2^-800 (|h + l| <
/// 2^-799) is taken as h = l = 0 with the error err + 2^-799, rounded up.
/// `ok` is cleared beyond the stage's range.  Rounding to nearest.
inline double_word double_word_input(double h, double l, double err, bool& ok) {
  if (!(std::fabs(h) < 0x1p800) || !(err < 0x1p700) || !std::isfinite(l)) {
    ok = false;
    return {};
  }
  if (!(std::fabs(h) >= 0x1p-800)) {
    h = l = 0;
    err = (err + 0x1p-799) * (1 + 0x1p-52);
  }
  const double m0 = std::nextafter(std::fmax(std::fabs(h) * (1 + 0x1p-52), 0x1p-60), HUGE_VAL);
  if (err * 0x1p96 <= m0) {
    const double q = err * 0x1p102 / m0;  // <= 64 (1 + 2^-52); may underflow to 0
    const int e = static_cast<int>(std::ceil(q * (1 + 0x1p-50)));
    return {h, l, m0, err > 0 && e < 1 ? 1 : e, 1};
  }
  return {h, l, std::nextafter(std::fmax(m0, err * 0x1p97), HUGE_VAL), 64, 1};
}

}  // namespace concur::detail
