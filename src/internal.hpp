#pragma once
// The judgment's steps on a prepared grasp, so that judge() prepares once.

#include "concur/criterion.hpp"
#include "concur/forces.hpp"
#include "concur/polygon.hpp"
#include "concur/sector.hpp"
#include "prepared.hpp"

namespace concur::detail {

std::array<sector_info, 3> sectors_of(const prepared& p);
criterion_result criterion_of(const prepared& p);
/// `cone_is_zero`, when given, is set when the closed cone {a : G a >= 0} is
/// {0} (no candidate extreme ray: not force closure).
force_closure_result force_closure_of(const prepared& p, bool* cone_is_zero = nullptr);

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
/// positions in double-word balls (prepared::dw()): each force coordinate
/// the double nearest to F_i / L and each coefficient the double nearest to
/// a_k / L, L = max_i |F_i|.  False (f and coefficients untouched) when the
/// balls do not show every one of them (no double-word frame, a value within
/// about 2^-100 of a rounding tie, or below 2^-1021 and not exactly 0).
bool nearest_unit_forces(const prepared& pr, const std::array<double, 3>& a, std::array<std::array<double, 3>, 3>& f,
                         std::array<double, 3>& coefficients);

}  // namespace concur::detail
