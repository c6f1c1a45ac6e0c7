// The frictional sectors' report: existence exactly, angles faithfully
// rounded (exact/angles.hpp).
#include "concur/sector.hpp"

#include "exact/angles.hpp"
#include "exact/rounding.hpp"
#include "internal.hpp"

namespace concur {
namespace detail {

std::array<sector_info, 3> sectors_of(const prepared& p) {
  std::array<sector_info, 3> out;
  const std::array<sector_angles, 3> angles = angles_of(p.data(), input_of(p.source()));
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = p.data().sector(i);
    const sector_angles& a = angles[static_cast<std::size_t>(i)];
    sector_info& s = out[static_cast<std::size_t>(i)];
    s.exists = se.exists;
    s.tangent = se.tangent;
    s.tie = se.tie;
    s.delta_deg = a.delta.value;
    s.delta_decimal = a.delta.decimal;
    if (a.half) {
      s.half_angle_deg = a.half->value;
      s.half_angle_decimal = a.half->decimal;
    }
    if (se.pyramid_edges > 0) {
      s.pyramid_edges = se.pyramid_edges;
      if (a.cone_half) {
        s.cone_half_angle_deg = a.cone_half->value;
        s.cone_half_angle_decimal = a.cone_half->decimal;
      }
      if (se.exists) {
        std::array<vector_3, 2> b;
        for (int sd = 0; sd < 2; ++sd)
          for (int d = 0; d < 3; ++d) b[sd][d] = rational(se.boundary3[sd][d]);
        s.boundary = b;
      }
    }
  }
  return out;
}

}  // namespace detail

std::array<sector_info, 3> frictional_sectors(const grasp& g) {
  const detail::nearest_everywhere nearest;  // as judge(): the same doubles in every mode
  return detail::sectors_of(detail::prepared(g));
}

}  // namespace concur
