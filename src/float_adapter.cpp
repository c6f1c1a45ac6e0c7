// The float reference through the exact judge's contract: a grasp rounded to
// doubles, and a float result in the shape of a judgment (judge --engine float).
#include "concur/float_reference.hpp"

#include <string>

namespace concur {

float_reference::grasp to_doubles(const grasp& g) {
  float_reference::grasp f;
  for (int i = 0; i < 3; ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    for (int d = 0; d < 3; ++d) {
      f.position[i][d] = nearest_double(g[i].position[d], at + ".position[" + std::to_string(d) + "]");
      f.inward_normal[i][d] = nearest_double(g[i].inward_normal[d], at + ".normal[" + std::to_string(d) + "]");
    }
    if (g[i].friction_coefficient) f.contact_mu[i] = nearest_double(*g[i].friction_coefficient, at + ".mu");
    for (std::size_t j = 0; j < g[i].edges.size(); ++j) {
      std::array<double, 3> e;
      for (int d = 0; d < 3; ++d)
        e[d] = nearest_double(g[i].edges[j][d], at + ".edges[" + std::to_string(j) + "][" + std::to_string(d) + "]");
      f.edges[i].push_back(e);
    }
  }
  f.mu = nearest_double(g.friction_coefficient(), "mu");
  return f;
}

judge_result as_judgment(const float_reference::result& f) {
  judge_result r;
  for (int i = 0; i < 3; ++i) {
    r.sectors[i].exists = f.sectors[i].exists;
    r.sectors[i].delta_deg = f.sectors[i].delta_deg;
    if (f.sectors[i].exists) r.sectors[i].half_angle_deg = f.sectors[i].half_angle_deg;
  }
  r.criterion.verdict = f.verdict;
  if (f.failed_step) r.criterion.failed_step = f.failed_step;
  for (const auto& p : f.permutations) {
    permutation_result q;
    q.i = p.i;
    q.j = p.j;
    q.k = p.k;
    q.inside = p.inside;
    q.boundary = p.boundary;
    q.outside = p.outside;
    q.satisfied = p.satisfied;
    r.criterion.permutations.push_back(q);
  }
  auto region = [](const float_reference::region& g) {
    polygon_result p;
    p.kind = g.kind;
    p.bounded = g.bounded;
    p.area = g.area;
    p.vertices = g.vertices;
    return p;
  };
  r.polygons.concurrent = region(f.polygon);
  r.polygons.equilibrium = region(f.equilibrium);
  r.polygons.cross_check.agree = f.verdict == (f.polygon.kind == polygon_kind::polygon);
  r.polygons.cross_check.reason = "float reference: criterion and float polygon compared with tolerance";
  r.forces.force_closure = f.force_closure;
  if (f.forces) {
    internal_force_witness w;
    w.forces = *f.forces;
    r.forces.witness = w;
  }
  return r;
}

}  // namespace concur
