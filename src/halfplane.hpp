#pragma once
/// @file halfplane.hpp
/// Exact intersection of closed half-planes bounded by sector boundaries and
/// triangle edges: the vertex enumeration behind both polygons' kinds and
/// vertices (docs/polygon.md).

#include <array>
#include <optional>
#include <vector>

#include "concur/polygon.hpp"
#include "exact/halfplane.hpp"
#include "prepared.hpp"

namespace concur::detail {

/// Approximate coordinates of a vertex, in the interval frame's scale (the
/// exact frame's times 2^-apex_exponent); nearly parallel lines are evaluated
/// from the exact construction in high precision.
std::array<double, 2> approximate(const prepared& pr, const vertex& v);
/// As above, from v's interval point (point_of on the interval frame).
std::array<double, 2> approximate(const prepared& pr, const vertex& v, const homogeneous_point<interval>& p);

/// The exact result of intersecting closed half-planes.
struct region {
  polygon_kind kind = polygon_kind::empty;
  bool bounded = true;
  std::vector<vertex> vertices;  ///< distinct vertices (unordered)
  /// For an unbounded region, a direction inside its recession cone (the sum
  /// of the unit approximations of the sector directions it holds): the
  /// output lists the finite vertices from the start of the boundary chain
  /// by it.  Exactness: approximation (an order, never a decision).
  std::optional<std::array<double, 2>> recession;
  /// The tie level of the signs the kind rests on: which crossings are
  /// feasible, the recession cone and the affine dimension (not the
  /// parallel and duplicate tests, which are about coincident structure).
  tie_level tie = tie_level::none;
};

/// Intersects the closed half-planes of `lines`; `may_be_unbounded` is false
/// for a set known to be bounded.  Requires all sectors to exist.
/// `inner`, when given, is the intersection of the non-edge lines' half-planes
/// (T when intersecting with the triangle): its vertices are tested against
/// the edges only and crossings of two non-edge lines are not enumerated again.
region intersect(const prepared& pr, const std::vector<hp_line>& lines, bool may_be_unbounded,
                 const region* inner = nullptr);

/// The half-planes of T, and of T ∩ triangle.
const std::vector<hp_line>& sector_lines();
const std::vector<hp_line>& sector_and_edge_lines();

}  // namespace concur::detail
