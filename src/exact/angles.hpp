#pragma once
/// @file angles.hpp
/// A grasp's printed sector angles, in degrees, each a faithful rounding of
/// the exact angle: one of the two doubles around it (docs/math.md section
/// 8c, docs/cli.md).
///
/// The angles are atan of square roots of exact ratios: tan^2 delta = c^2 /
/// perp and tan^2 psi = (p^2 perp - q^2 c^2) / (q^2 N k) (planar.hpp's
/// names, mu = p / q), and for a pyramid's wedge with boundaries a and b
/// tan(theta / 2) = |a x b| / (|a| |b| + a.b) = (|a| |b| - a.b) / |a x b|.
/// Three stages, each proving its rounding faithful or passing on: the
/// ratios in double-word balls straight from the double inputs (the lazy
/// setup) or from the exact integers, through dw_atan.hpp's arctangent;
/// then MPFR at 128 bits and more with directed rounding, from the exact
/// integers.  Exact zeros (a normal in the plane) print 0, a normal along
/// the plane's normal 90.
///
/// Rounding: sets its own (to nearest) for the balls.

#include <array>
#include <optional>
#include <string>

namespace concur::detail {

class planar_data;
struct planar_input;

/// An angle's faithful rounding, and when the angle is below binary64's
/// normal range (0 < angle < 2^-1022) its decimal with 17 significant
/// digits (else "").
struct certified_angle {
  double value = 0;
  std::string decimal;
};

struct sector_angles {
  certified_angle delta;                      ///< the angle between the normal and the contact plane
  std::optional<certified_angle> half;       ///< the sector's half-angle, when the sector exists
  std::optional<certified_angle> cone_half;  ///< pyramid: the circular cone's at mu, when that has a sector
};

/// The angles of the three sectors of `data` (whose inputs are `in`).
std::array<sector_angles, 3> angles_of(const planar_data& data, const planar_input& in);

}  // namespace concur::detail
