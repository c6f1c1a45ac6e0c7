#pragma once
/// @file field.hpp
/// The one exact number layer of concur: elements of Q(sqrt D1, sqrt D2, sqrt D3),
/// their interval enclosures, and the exact sign.
///
/// An element is held as the 8 integer coefficients of the multilinear
/// polynomial  sum_m c[m] * prod_{k in m} sqrt(D_k)  (bit k of the mask m
/// stands for sqrt(D_{k+1})).  The D_k are non-negative integers.  The
/// representation is over Z[x1,x2,x3]/(x_k^2 - D_k) and need not be unique
/// (a D that is a perfect square, D3 = D1*D2, ...): the sign is computed by
/// an identity that holds for the real values whatever the dependence.
///
/// Exactness: exact.  Interval enclosures are rigorous (rounding protected).

#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>
#include <gmpxx.h>
#include <mpfr.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "exact/rounding.hpp"
#include "exact/sign.hpp"

namespace concur::detail {

/// The fallback's integer type (CGAL::Mpzf; docs/performance.md says why).
using exact_int = CGAL::Mpzf;
/// The exact integer of a GMP integer.  CGAL 5.5's Mpzf(mpz_class) drops the
/// sign and mishandles zero, so go through the magnitude.
inline exact_int to_exact(const mpz_class& z) {
  const int s = sgn(z);
  if (s == 0) return exact_int(0);
  const exact_int m{mpz_class(abs(z))};
  return s > 0 ? m : -m;
}

/// Interval type used with the rounding mode set upward (inside a Protector).
using interval = CGAL::Interval_nt_advanced;

/// The radicands D_1..D_3 and the products of their subsets.
struct radicands {
  std::array<exact_int, 8> product;  ///< product[m] = prod_{k in m} D_k
  std::array<interval, 3> root;      ///< enclosures of sqrt(D_k), computed in upward mode
  explicit radicands(const std::array<mpz_class, 3>& d);
};

/// An element of Z[sqrt D1, sqrt D2, sqrt D3].
struct element {
  std::array<exact_int, 8> c{};
  const radicands* r = nullptr;
  std::uint8_t used = 0;  ///< union of the masks with a coefficient that may be non-zero

  element() = default;
  element(const radicands* rad, const exact_int& constant) : r(rad) { set(0, constant); }
  void set(int mask, const exact_int& v) {
    c[static_cast<std::size_t>(mask)] = v;
    if (!CGAL::is_zero(v)) used |= static_cast<std::uint8_t>(1u << mask);
  }
};

element operator+(const element& a, const element& b);
element operator-(const element& a, const element& b);
element operator-(const element& a);
element operator*(const element& a, const element& b);

/// The exact sign (-1, 0, +1) of the real value of `x`.
int sign(const element& x);

/// Rigorous enclosure of the value of `x`; call in default rounding mode.
CGAL::Interval_nt<false> enclose(const element& x);

/// The value of x to about out's precision (every operation rounded to
/// nearest): an approximation, not an enclosure.
void evaluate(mpfr_t out, const element& x);

/// x / y * 2^shift to about double precision, evaluated with 1024-bit MPFR
/// (for approximations of exact constructions whose double interval is wide).
double approx_ratio(const element& x, const element& y, long shift);

/// Interval enclosure of z * 2^shift (default rounding mode in, any out).
std::pair<double, double> enclose(const mpz_class& z, long shift);

/// The first and cheapest stage of every sign: a double evaluation that
/// carries a bound on its own error (a dynamic filter in the manner of
/// Shewchuk's and of CGAL's static filters).  `v` is the value computed in
/// floating point, `m` the same expression evaluated on the inputs' magnitude
/// bounds with every - replaced by + (also in floating point), `e` an error
/// count: an input 64, a sum max(e_a, e_b) + 1, a product e_a + e_b + 2, an
/// exact constant 0.
///
/// Inputs: for each exact real x a double x~ and a magnitude m with
/// |x - x~| <= 2^-44 m, |x~| <= m, and m = 0 or m >= 2^-60 (filter_input).  Then, in any
/// rounding mode (the unit error of one operation is below 2^-52, 2^-1074
/// absolutely on underflow), by induction on the expression with
/// t(e) = (1 + 2^-50)^e - 1 and F the exact magnitude expression:
///   |v - x| <= t(e) F,  |v| <= (1 + t(e)) F,  m >= F (1 - 2^-52)^e,
/// for every node with t(e) <= 2^-25 (a product needs t_a t_b <= 2^-50); an
/// input has t(64) >= 2^-44.  Each product of inputs adds 64 to e, so
/// e <= 1000 bounds the degree by 15 and every non-zero F by 2^-900 from below:
/// no magnitude underflows, and an underflowing value product errs by at most
/// 2^-1074 <= 2^-52 F.  For e <= 1000, t(e) < 0.98 * 2^-40, so |v| > 2^-40 m
/// proves sign(x) = sign(v), and m = 0 proves x = 0.  m >= 2^1000 (or inf, NaN)
/// decides nothing, which also covers overflow.
struct filtered {
  /// (value, magnitude) in one vector register: a sum or product is one
  /// instruction for both (GCC/Clang vector extension).
  using pair = double __attribute__((vector_size(16)));
  pair vm = {0, 0};
  int e = 0;

  filtered() = default;
  filtered(double v, double m, int e_) : vm{v, m}, e(e_) {}
  filtered(pair p, int e_) : vm(p), e(e_) {}
  double v() const { return vm[0]; }
  double m() const { return vm[1]; }
};
namespace filter_detail {
using bits = long long __attribute__((vector_size(16)));
/// -v, m: flips the value's sign bit only (exact in every rounding mode).
[[gnu::always_inline]] inline filtered::pair negate_value(filtered::pair p) {
  return reinterpret_cast<filtered::pair>(reinterpret_cast<bits>(p) ^ bits{static_cast<long long>(1ULL << 63), 0});
}
}  // namespace filter_detail
[[gnu::always_inline]] inline filtered operator+(const filtered& a, const filtered& b) {
  return {a.vm + b.vm, (a.e > b.e ? a.e : b.e) + 1};
}
[[gnu::always_inline]] inline filtered operator-(const filtered& a, const filtered& b) {
  return {a.vm + filter_detail::negate_value(b.vm), (a.e > b.e ? a.e : b.e) + 1};  // v_a - v_b, m_a + m_b
}
[[gnu::always_inline]] inline filtered operator-(const filtered& a) { return {filter_detail::negate_value(a.vm), a.e}; }
[[gnu::always_inline]] inline filtered operator*(const filtered& a, const filtered& b) {
  return {a.vm * b.vm, a.e + b.e + 2};
}

/// The sign the filter proves (-1, 0, +1), or none.
[[gnu::always_inline]] inline uncertain_sign filtered_sign(const filtered& x) {
  const double v = x.v(), m = x.m();
  if (!(m < 0x1p1000) || x.e > 1000) return uncertain_sign::indeterminate();
  const double bound = m * 0x1p-40;
  if (v > bound) return uncertain_sign(1);
  if (v < -bound) return uncertain_sign(-1);
  if (m == 0) return uncertain_sign(0);
  return uncertain_sign::indeterminate();
}

/// The filter's input for an exact real known to lie in `x`; call with the
/// rounding mode upward.  `ok` is cleared when x is not finite.
filtered filter_input(const interval& x, bool& ok);

/// The centre of an interval (an approximation of what it encloses).
inline double midpoint(const interval& v) { return 0.5 * v.inf() + 0.5 * v.sup(); }

/// CGAL::sqrt of an interval, the same two doubles, without CGAL's switch to
/// rounding downward and back for the lower end (two mode switches, about
/// 19 ns): call in upward rounding, as every interval operation.  The upper
/// end is sqrt rounded upward, s; the lower end RD(sqrt(inf)) is s itself
/// when s * s = inf exactly (fma(s, s, -inf) = 0: s^2 - inf >= 0, and a
/// positive value never rounds upward to 0), else the double below s (the
/// root is not a double, so RD and RU of it are neighbours); 0 when inf is
/// not positive, as CGAL's.
inline interval sqrt_upward(const interval& x) {
  const double hi = CGAL::IA_sqrt_up(x.sup());
  double lo = 0;
  if (x.inf() > 0) {
    lo = CGAL::IA_sqrt_up(x.inf());
    if (lo < HUGE_VAL && std::fma(lo, lo, -x.inf()) != 0) {
      std::uint64_t bits;
      std::memcpy(&bits, &lo, sizeof lo);
      --bits;  // the next double toward 0 (lo > 0 and finite)
      std::memcpy(&lo, &bits, sizeof lo);
    }
  }
  return interval(lo, hi);
}

/// Sign of an interval if it is finite and excludes zero or is exactly {0};
/// else none.
inline uncertain_sign interval_sign(const interval& v) {
  const double lo = v.inf(), hi = v.sup();
  if (!std::isfinite(lo) || !std::isfinite(hi)) return uncertain_sign::indeterminate();  // never decide on inf or NaN
  if (lo > 0) return uncertain_sign(1);
  if (hi < 0) return uncertain_sign(-1);
  if (lo == 0 && hi == 0) return uncertain_sign(0);
  return uncertain_sign::indeterminate();
}

}  // namespace concur::detail
