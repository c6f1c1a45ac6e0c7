#pragma once
/// @file judgment.hpp
/// One grasp judged once: the prepared grasp, its exact regions and the
/// result, shared by judge() and draw() (which pictures the same regions).

#include "concur/judge.hpp"
#include "exact/rounding.hpp"
#include "halfplane.hpp"
#include "internal.hpp"

namespace concur::detail {

/// The exact half-plane intersections: T, and T ∩ triangle (both empty when
/// a sector is missing; the second also when T is).
struct exact_regions {
  region concurrent, equilibrium;
};
exact_regions regions_of(const prepared& pr);

/// Both polygons and the cross-check from the regions; `boolean_polygon =
/// false` is judge --fast (no CGAL boundary).
polygon_analysis polygons_of(const prepared& pr, const criterion_result& crit, const exact_regions& regions,
                             bool boolean_polygon);

/// The whole judgment of g (g must outlive it).  Not copyable: the prepared
/// grasp's caches belong to it.
struct judgment {
  judgment(const grasp& g, const judge_settings& settings);
  /// Rounding to nearest for the whole judgment, whatever the caller's
  /// mode (first, so that it covers the setup too): every printed double is
  /// then the same in every mode (tests/test_polygon.cpp).
  nearest_everywhere rounding;
  prepared pr;
  exact_regions regions;
  judge_result result;
};

}  // namespace concur::detail
