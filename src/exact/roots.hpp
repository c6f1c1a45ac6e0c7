#pragma once
/// @file roots.hpp
/// Real roots of integer polynomials, isolated exactly (CGAL's
/// Algebraic_kernel_d_1 over CORE integers, in src/exact/roots.cpp, the one
/// translation unit that includes it), and exact arithmetic on isolating
/// intervals (bisection) for the critical friction coefficient.

#include <gmpxx.h>

#include <vector>

namespace concur::detail {

/// A polynomial with integer coefficients, of x^0, x^1, ... (no trailing zeros).
using int_polynomial = std::vector<mpz_class>;

/// One real root: `polynomial` (squarefree, primitive, positive leading
/// coefficient) has exactly one root in [lower, upper], and it is this one;
/// lower == upper when the root is known to be rational.
struct real_root {
  int_polynomial polynomial;
  mpq_class lower, upper;
  bool rational = false;
  std::vector<int> sources;  ///< indices of the input polynomials that vanish here
};

/// The distinct real roots >= at_least of the given polynomials, ascending
/// (equal roots of different polynomials merged, their sources together).
/// Zero polynomials and constants contribute nothing.
/// @throws concur::detail::cgal_core_failure when CGAL CORE reports an error.
std::vector<real_root> real_roots(const std::vector<int_polynomial>& polynomials, const mpq_class& at_least);

/// The squarefree part of p (CGAL's Make_square_free_1): primitive, positive
/// leading coefficient.
int_polynomial squarefree(const int_polynomial& p);

/// The sign of p at x, exactly.
int sign_at(const int_polynomial& p, const mpq_class& x);

/// Halves the isolating interval of r (exact bisection; r stays isolated).
void bisect(real_root& r);

}  // namespace concur::detail
