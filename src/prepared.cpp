// A grasp prepared for the exact layer: the view of its numbers, and the
// approximate positions the force witness is written in.
#include "prepared.hpp"

namespace concur::detail {

planar_input input_of(const grasp& g) {
  planar_input in;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    in.position[k] = &g[i].position;
    in.normal[k] = &g[i].inward_normal;
    in.mu[k] = &g.friction_coefficient(i);
    if (!g[i].edges.empty()) in.edges[k] = &g[i].edges;
  }
  return in;
}

std::array<double, 3> prepared::approx_position(int i) const {
  if (data_.from_doubles()) return data_.double_position(i);
  const vector_3& r = grasp_[i].position;
  return {r[0].get_d(), r[1].get_d(), r[2].get_d()};
}

}  // namespace concur::detail
