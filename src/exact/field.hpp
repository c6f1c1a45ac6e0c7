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

#include <array>
#include <cmath>
#include <cstdint>

namespace concur::detail {

/// The fallback's integer type (CGAL::Mpzf: measured ~5x faster than mpq).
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

/// x / y * 2^shift to about double precision, evaluated with 1024-bit MPFR
/// (for approximations of exact constructions whose double interval is wide).
double approx_ratio(const element& x, const element& y, long shift);

/// Interval enclosure of z * 2^shift (default rounding mode in, any out).
std::pair<double, double> enclose(const mpz_class& z, long shift);

/// Sign of an interval if it is finite and excludes zero or is exactly {0};
/// else 2 (undecided).
inline int interval_sign(const interval& v) {
  const double lo = v.inf(), hi = v.sup();
  if (!std::isfinite(lo) || !std::isfinite(hi)) return 2;  // never decide on inf or NaN
  if (lo > 0) return 1;
  if (hi < 0) return -1;
  if (lo == 0 && hi == 0) return 0;
  return 2;
}

}  // namespace concur::detail
