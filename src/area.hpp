#pragma once
// The concurrent polygon's area from its exact vertices, certified
// (docs/cli.md "area", docs/math.md 6).

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "halfplane.hpp"
#include "prepared.hpp"

namespace concur::detail {

struct certified_area {
  double value = 0;     ///< a faithful rounding of the area (see polygon_result::area)
  std::string decimal;  ///< 17 significant digits, when beyond binary64's normal range
  bool certified = false;  ///< false only when 16,384-bit intervals could not settle it
};

/// The area of the bounded 2-dimensional region `r` (object frame).
/// `order` lists r's vertex indices counter-clockwise as the approximations
/// put them; when exact signs show that order wrong (vertices closer than
/// their approximations' error), it is replaced by the true one.
/// Stage 1: double intervals on the interval frame; stage 2: double-word
/// balls on the exact data; stage 3: MPFR intervals (the ladder's frame,
/// then the exact frame at 128, 256, ..., 16384 bits).
/// Each vertex's point P / W in the interval frame, as double intervals
/// (nothing where W's interval holds 0): computed once, read by both below.
using interval_points = std::vector<std::optional<vec2<interval>>>;
interval_points points_of(const prepared& pr, const region& r);

certified_area area_of(const prepared& pr, const region& r, std::vector<std::size_t>& order, const interval_points& at);

/// A point in the object frame: its doubles, and for each coordinate beyond
/// binary64's normal range (|x| > DBL_MAX, or 0 < |x| < DBL_MIN) its decimal
/// with 17 significant digits (empty otherwise).
struct certified_xyz {
  std::array<double, 3> value{};
  std::array<std::string, 3> decimal{};
  bool out_of_range() const { return !decimal[0].empty() || !decimal[1].empty() || !decimal[2].empty(); }
};

/// The vertices r.vertices[which[k]] in the object frame, from their exact
/// values: each coordinate a faithful rounding of the exact one, exact zeros
/// 0 (docs/math.md 8: double intervals, double-word balls, then MPFR
/// intervals at 128 to 16,384 bits within 2^-80 of each coordinate before
/// the one rounding).  Falls back to the plain approximation only if 16,384
/// bits do not suffice (never seen).
std::vector<certified_xyz> vertices_of(const prepared& pr, const region& r, const std::vector<std::size_t>& which,
                                       const interval_points& at);

/// Any point P / W of the frames in the object frame, as vertices_of gives
/// a vertex: `quick` is it in the interval frame (computed in upward
/// rounding), `balls(s)` it in the balls' frame s.f (called in rounding to
/// nearest, when the intervals show no faithful rounding), `exact()` it in
/// the exact frame
/// (called when the balls do not either).  Nothing when 16,384 bits do not
/// settle it or W is 0.
std::optional<certified_xyz> certified_point(const prepared& pr, const homogeneous_point<interval>& quick,
                                            const std::function<homogeneous_point<dw_ball>(const dw_setup&)>& balls,
                                            const std::function<homogeneous_point<element>()>& exact);

}  // namespace concur::detail
