#pragma once
// The printed internal-force witness (src/printed_forces.cpp): its forces
// from its edge coefficients, and the exact check that each lies strictly
// inside its cone.  Used by force_closure_of (forces.cpp).

#include <array>
#include <optional>
#include <vector>

#include <gmpxx.h>

#include "prepared.hpp"

namespace concur::detail {

/// x as an integer times 2^-shift for every x of `xs` (finite doubles are
/// dyadic): the exact values of printed doubles, over one common scale.
std::array<mpz_class, 3> dyadic(const std::array<double, 3>& f, long& shift);

/// Whether the exact value of the doubles f lies strictly inside contact
/// i's friction cone: circular, |f x n|^2 < mu^2 (f.n)^2 with f.n > 0, i.e.
/// |f|^2 |n|^2 < (1 + mu^2) (f.n)^2 (decided by the double filter, then
/// interval arithmetic, when they can, exactly otherwise); a pyramid,
/// strictly inside each of its facets (exactly; the facets by gift
/// wrapping, pyramid.hpp, computed into `facets` on first need).
bool strictly_inside(const prepared& pr, int i, const std::array<double, 3>& f,
                     std::optional<std::vector<std::array<mpz_class, 3>>>& facets);

/// Strict membership of the exact value of the doubles f in a circular
/// friction cone, f.n > 0 and |f x n|^2 < mu^2 (f.n)^2, in the double filter
/// (exact/field.hpp: a bound proved in every rounding mode, so no mode
/// switch): +1 when the filter proves it, -1 when it proves the opposite, 0
/// when it cannot tell.  Each component of n and mu is the exact value or
/// that value rounded toward zero from the normal range (2^-1000 to 2^1000),
/// 0 only for an exact 0; mu > 0.
int inside_circular_by_filter(const std::array<double, 3>& n, double mu, const std::array<double, 3>& f);

/// The printed forces and coefficients of the witness a (edge
/// coefficients: F_1 = a0 E12 + a1 E13, F_2 = -a0 E12 + a2 E23, F_3 = -a1
/// E13 - a2 E23 with the exact edges E_ij = R_j - R_i), from the exact
/// positions in double-word balls (the map of prepared::dw_frame()): each
/// force coordinate the double nearest to F_i / L and each coefficient the
/// double nearest to a_k / L, L = max_i |F_i|.  False (f and coefficients untouched) when the
/// balls do not show every one of them (no double-word frame, a value within
/// about 2^-100 of a rounding tie, or below 2^-1021 and not exactly 0).
bool nearest_unit_forces(const prepared& pr, const std::array<double, 3>& a, std::array<std::array<double, 3>, 3>& f,
                         std::array<double, 3>& coefficients);

/// The witness's forces from its edge coefficients a (f_1 = a0 e12 + a1 e13,
/// f_2 = -a0 e12 + a2 e23, f_3 = -a1 e13 - a2 e23, the e's between the
/// approximate contacts), scaled so that the largest has length 1; the
/// coefficients take the same scale.  std::hypot keeps the lengths finite
/// and non-zero at any input scale.
void unit_forces(const std::array<std::array<double, 3>, 3>& r, std::array<double, 3>& a,
                 std::array<std::array<double, 3>, 3>& f);

/// The contact positions as doubles (prepared::approx_position), or, when
/// some coordinate lies beyond 2^+-1000, all of them times one power of two
/// 2^-shift that brings the largest to about 1 (exact scaling, then one
/// rounding each).
std::array<std::array<double, 3>, 3> positions_in_range(const prepared& pr, long& shift);

}  // namespace concur::detail
