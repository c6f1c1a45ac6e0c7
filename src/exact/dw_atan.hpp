#pragma once
/// @file dw_atan.hpp
/// The arctangent, in degrees, of a double-word ball (dw_ball.hpp): the
/// printed angles' second stage (src/exact/angles.cpp; docs/math.md
/// section 8c).
///
/// atan t = atan c + atan r with c = k / 64 (k = round(64 t), exact) and
/// r = (t - c) / (1 + t c), |r| <= 1/128 plus t's radius; atan r by its
/// alternating series to r^9 / 9, r (1 - r^2 Q(r^2)), the rest below
/// rho^11 / 11 for rho the ball's bound on |r|; Q (about 1/3, and only
/// needed to about 2^-50 since r^2 <= 2^-12) in doubles with a proved
/// bound.  atan(k / 64) 180 / pi and 180 / pi are balls made once from
/// MPFR at 256 bits.  Every other operation is a ball operation, so the
/// result encloses the angle of every real in t, within about 2^-61 of it.
///
/// Rounding: to nearest, which the caller sets (nearest_rounding), as for
/// every ball operation.

#include "exact/dw_ball.hpp"

namespace concur::detail {

/// atan(t) 180 / pi for the reals t of the ball, t about [0, 1] (|hi| <=
/// 1 + 2^-8, radius at most 2^-10, and |r| <= 1/64 after the reduction;
/// else dw_unknown()).
dw_ball dw_atan_degrees(const dw_ball& t);

/// atan(sqrt(x 2^e)) 180 / pi for the reals x >= 0 of the ball x, by
/// dw_atan_degrees of sqrt(x 2^e) when x 2^e < 1, else 90 minus that of
/// sqrt(2^-e / x) (so that the argument is at most 1).  An exact zero gives
/// an exact zero; dw_unknown() when x is not clearly positive or x 2^e is
/// below 2^-1800; above 2^1800 the angle is 90 within 2^-893, returned so.
dw_ball dw_atan_sqrt_degrees(const dw_ball& x, long e);

}  // namespace concur::detail
