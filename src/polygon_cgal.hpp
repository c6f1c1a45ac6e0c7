#pragma once
/// @file polygon_cgal.hpp
/// The CGAL seam: the concurrent polygon's boundary by CGAL Boolean
/// intersection (src/polygon_cgal.cpp is the one translation unit that
/// includes CGAL's Boolean set operations).

#include <array>
#include <vector>

#include "prepared.hpp"

namespace concur::detail {

/// 2D geometry from CGAL Boolean intersection (sqrt kernel), in the interval
/// frame's scaling (the exact frame's apexes times 2^-apex_exponent).
struct cgal_region {
  bool nonempty = false;
  std::vector<std::array<double, 2>> vertices;  ///< CCW, approximate; clipping vertices included
};

/// T (and T ∩ triangle when `with_triangle`) by Boolean intersection of the
/// sectors clipped to triangles (r_i, r_i + lambda_i d_i-, r_i + lambda_i d_i+),
/// lambda in the interval frame's units.
cgal_region cgal_intersection(const prepared& pr, const std::array<double, 3>& lambda, bool with_triangle);

/// Whether every number the CGAL cones are built from lies within 2^+-300,
/// and within 2^300 of each other (zeros aside), so that the lazy kernel's double approximations and their
/// products stay normal.  Beyond it (magnitudes ~1e-360 beside 1 in one
/// grasp) CGAL 5.5's sweep was seen to reach an unreachable branch
/// (fuzz_shapes, UBSan): the caller then takes the exact vertices.
bool cgal_frame_fits(const prepared& pr);

/// For the tests: the meeting points of the nine clipping-triangle edges'
/// lines (sector i clipped at lambda[i], as cgal_intersection clips it),
/// every pair that meets in one point, built by the sweep's kernel with the
/// rounding mode `rounding` (FE_*) set, then checked exactly in CORE.
struct meeting_point_check {
  int pairs = 0;           ///< pairs of lines meeting in one point
  int enclosing = 0;       ///< whose kernel interval holds the exact point (both coordinates)
  int cgal_enclosing = 0;  ///< whose interval from CGAL's own construction holds it
  int tight = 0;           ///< whose kernel interval is at most 4 ulps wide (both coordinates)
  int cgal_tight = 0;      ///< likewise for CGAL's own construction
  int narrower = 0;        ///< whose kernel interval is strictly inside CGAL's in some coordinate
  int wide = 0;            ///< whose CGAL interval is wider than 2^-40 of its magnitude (some coordinate)
  int wide_tight = 0;      ///< of those, whose kernel interval is at most 4 ulps wide
  int wider = 0;           ///< whose kernel interval is not inside CGAL's (never expected)
  /// The kernel's Compare_xy_2 on every pair of those points and of the
  /// clipping vertices, and its Orientation_2 of every such point against
  /// each line's two clipping vertices, against CORE's exact predicates.
  int compared = 0, compared_by_balls = 0, compared_right = 0;
  int oriented = 0, oriented_by_balls = 0, oriented_right = 0;
};
/// `predicates` false: the meeting points only (no comparisons, no orientations).
meeting_point_check check_meeting_points(const prepared& pr, const std::array<double, 3>& lambda, int rounding,
                                         bool predicates = true);

}  // namespace concur::detail
