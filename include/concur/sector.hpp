#pragma once
/// @file sector.hpp
/// Planar frictional sectors: friction cone of contact i intersected with the
/// contact plane.

#include "concur/grasp.hpp"
#include "concur/tie_level.hpp"

#include <array>
#include <optional>
#include <string>

namespace concur {

/// What is known about one frictional sector.
///
/// The sector exists iff s_i != 0 and D_i > 0 (the paper's delta_i < alpha);
/// `tangent` is the exact case D_i = 0, where the plane touches the cone along
/// one ray and the sector does not exist.  See docs/math.md.
struct sector_info {
  bool exists = false;   ///< Exactness: exact.
  bool tangent = false;  ///< Exactness: exact.
  /// delta_i, the angle between the inward normal and the contact plane, in
  /// degrees.  Exactness: a faithful rounding of the exact angle (one of the
  /// two doubles around it; 0 exactly when the normal lies in the plane,
  /// 90 when it is along the plane's normal).
  double delta_deg = 0;
  /// psi_i, the sector's half-angle in degrees (cos psi = cos alpha / cos delta),
  /// empty when the sector does not exist.  Exactness: a faithful rounding.
  std::optional<double> half_angle_deg;
  /// The angle as a decimal with 17 significant digits when it is below
  /// binary64's normal range (0 < angle < 2^-1022, where the double is 0 or
  /// a subnormal); "" otherwise.  The CLI prints the decimal instead of the
  /// number then (docs/cli.md).
  std::string delta_decimal, half_angle_decimal, cone_half_angle_decimal;
  /// How close existence came to a tie: exact when tangent, near when no
  /// double evaluation could settle it (judge_result::ties).
  tie_level tie = tie_level::none;

  // The pyramid model (contact::edges, docs/pyramids.md): the sector is the
  // wedge the pyramid leaves in the contact plane, `half_angle_deg` half its
  // opening angle.
  /// The pyramid's number of edges; 0 for the circular cone.
  std::size_t pyramid_edges = 0;
  /// The wedge's boundary directions in the object frame, clockwise (d-) then
  /// counter-clockwise (d+) seen from K, when the sector exists: integer
  /// vectors, each in lowest terms.  Exactness: exact.
  std::optional<std::array<vector_3, 2>> boundary;
  /// The circular cone's sector half-angle at the contact's friction
  /// coefficient, for comparison (how much the pyramid narrows it); empty
  /// when that sector does not exist.  Exactness: a faithful rounding.
  std::optional<double> cone_half_angle_deg;
};

/// The three sectors of a grasp, contact order.
/// Exactness: `exists` and `tangent` exact; angles faithfully rounded.
std::array<sector_info, 3> frictional_sectors(const grasp& g);

}  // namespace concur
