// A grasp prepared for the exact layer: the view of its numbers, and the
// approximate positions the force witness is written in.
#include "prepared.hpp"

#include "exact/rounding.hpp"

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

namespace {
/// A vertex's slot in the per-grasp caches: by its ordered pair of lines
/// (9 x 9), then the three apexes.
std::size_t vertex_key(const vertex& v) {
  auto index = [](const hp_line& l) { return static_cast<std::size_t>(l.kind) * 3 + static_cast<std::size_t>(l.apex); };
  return v.apex >= 0 ? 81 + static_cast<std::size_t>(v.apex) : index(v.a) * 9 + index(v.b);
}
}  // namespace

const vec2<mp_interval>* prepared::mp_point(const vertex& v) const {
  const std::size_t key = vertex_key(v);
  if (!mp_points_) mp_points_ = std::make_unique<std::array<std::unique_ptr<mp_point_slot>, 84>>();
  std::unique_ptr<mp_point_slot>& slot = (*mp_points_)[key];
  if (!slot) {
    slot = std::make_unique<mp_point_slot>();
    const homogeneous_point<mp_interval> h = point_of(mp_frame(), v);
    slot->ok = !h.w.contains_zero();
    if (slot->ok) slot->p = {h.x / h.w, h.y / h.w};
  }
  return slot->ok ? &slot->p : nullptr;
}

CONCUR_DW_HOT const vec2<dw_ball>& prepared::dw_point(const vertex& v) const {
  if (!dw_points_) dw_points_ = std::make_unique<std::array<std::optional<vec2<dw_ball>>, 84>>();
  std::optional<vec2<dw_ball>>& slot = (*dw_points_)[vertex_key(v)];
  if (!slot) {
    const nearest_rounding nearest;
    const homogeneous_point<dw_ball> h = point_of(dw_->f, v);
    slot = vec2<dw_ball>{h.x / h.w, h.y / h.w};
  }
  return *slot;
}

const dw_setup* prepared::dw() const {
  const dw_setup* s = dw_frame();
  return s && s->ok ? s : nullptr;
}

const dw_setup* prepared::dw_frame() const {
  if (!dw_) dw_ = std::make_unique<dw_setup>(make_dw_setup(data_, input_of(grasp_)));
  return dw_->frame_ok ? dw_.get() : nullptr;
}

}  // namespace concur::detail
