#pragma once
/// @file polygon.hpp
/// The internal force concurrent polygon T = S1 ∩ S2 ∩ S3 (closed sectors),
/// the equilibrium polygon T ∩ (closed contact triangle), and the cross-check
/// of T against the paper's criterion (docs/design.md 1.2; docs/polygon.md).

#include "concur/grasp.hpp"
#include "concur/tie_level.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace concur {

/// Dimension class of a closed convex set in the contact plane.
/// `segment` covers bounded segments and rays (1-dimensional sets).
enum class polygon_kind { empty, point, segment, polygon };

/// A closed convex region of the contact plane.
struct polygon_result {
  polygon_kind kind = polygon_kind::empty;  ///< Exactness: exact.
  bool bounded = true;                      ///< Exactness: exact (the empty set is bounded).
  /// Area in the object frame's units, for bounded polygons only, computed
  /// from the exact area (docs/cli.md, "area"): a faithful rounding of it
  /// (one of the two doubles around it); never 0 for a polygon within
  /// binary64's range.
  /// Beyond binary64's normal range it is the nearest double (0 or inf, or
  /// a subnormal) and `area_decimal` holds the value.
  /// Exactness: certified approximation.
  std::optional<double> area;
  /// The area as a decimal with 17 significant digits ("6.6581693696864714e-421"),
  /// only when it is beyond binary64's normal range [2^-1022, DBL_MAX];
  /// empty otherwise.
  std::string area_decimal;
  /// The finite vertices, object frame.  Bounded polygon: counter-clockwise
  /// about K.  Point: the point.  Segment: its endpoints (one for a ray).
  /// Unbounded polygon: the finite vertices along the boundary.
  /// Exactness: each coordinate a faithful rounding of the exact vertex's
  /// (exactly 0 prints as 0; docs/cli.md, "vertices").
  std::vector<std::array<double, 3>> vertices;
  /// Empty unless some vertex coordinate is beyond binary64's normal range
  /// (|x| > DBL_MAX, or 0 < |x| < DBL_MIN): then one entry per vertex, the
  /// decimal (17 significant digits) of each such coordinate and "" for the
  /// others; the JSON prints those coordinates as these strings.
  std::vector<std::array<std::string, 3>> vertex_decimals;
};

/// Does the paper's criterion say what the polygon is?
struct cross_check_result {
  bool agree = true;  ///< criterion.verdict == (kind == polygon)
  std::string reason;  ///< a concrete sentence on why they agree or differ
};

struct polygon_analysis {
  polygon_result concurrent;   ///< T = S1 ∩ S2 ∩ S3; empty when a sector is missing
  polygon_result equilibrium;  ///< T ∩ closed contact triangle
  cross_check_result cross_check;
  /// How close deciding the concurrent polygon's kind came to a tie (see
  /// judge_result::ties).
  tie_level concurrent_tie = tie_level::none;
};

/// Builds both polygons and the cross-check (the criterion is run too).
/// Exactness: kinds, boundedness and the cross-check are exact; areas and
/// vertices are approximations of exact values.
polygon_analysis analyse_polygons(const grasp& g);

const char* to_string(polygon_kind k);

}  // namespace concur
