// The float reference: the paper's algorithm in doubles, trigonometry and an
// epsilon, written the way a careful user would.  The one place in concur
// where the paper's tolerance lives; nothing here is exact.
#include "concur/float_reference.hpp"

#include <cmath>

namespace concur::float_reference {
namespace {

using v3 = std::array<double, 3>;
v3 sub(const v3& a, const v3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
v3 add(const v3& a, const v3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
v3 mul(double s, const v3& a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(const v3& a, const v3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
v3 cross(const v3& a, const v3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const v3& a) { return std::sqrt(dot(a, a)); }
v3 unit(const v3& a) { return mul(1 / norm(a), a); }

constexpr double pi = 3.14159265358979323846;

}  // namespace

result judge(const grasp& g, const options& opt) {
  result out;
  const double eps = opt.epsilon;
  const v3 kraw = cross(sub(g.position[1], g.position[0]), sub(g.position[2], g.position[1]));
  if (!(norm(kraw) > 0)) {
    out.failed_step = 1;
    return out;
  }
  const v3 k = unit(kraw);
  // In-plane orthonormal basis for the 2D steps.
  const v3 e1 = unit(sub(g.position[1], g.position[0])), e2 = cross(k, e1);
  auto to2 = [&](const v3& x) { return std::array<double, 2>{dot(x, e1), dot(x, e2)}; };

  std::array<std::array<double, 2>, 3> apex, axis;
  std::array<std::array<std::array<double, 2>, 2>, 3> dir;
  std::array<double, 3> psi{};
  bool all = true;
  for (int i = 0; i < 3; ++i) {
    const double mu = g.contact_mu[i] >= 0 ? g.contact_mu[i] : g.mu;
    const double nn = norm(g.inward_normal[i]);
    sector& s = out.sectors[i];
    if (!(nn > 0)) {
      all = false;
      continue;
    }
    const v3 nb = mul(1 / nn, g.inward_normal[i]);
    const double lambda = std::acos(std::max(-1.0, std::min(1.0, dot(k, nb))));
    const double delta = std::abs(pi / 2 - lambda), alpha = std::atan(mu);
    s.delta_deg = delta * 180 / pi;
    if (!(delta < alpha)) {  // Step 1
      all = false;
      continue;
    }
    s.exists = true;
    if (opt.formula == half_angle_formula::corrected)
      psi[i] = std::acos(std::min(1.0, std::cos(alpha) / std::cos(delta)));
    else
      psi[i] = std::asin(std::sqrt(std::max(0.0, 1 - std::pow(std::tan(delta) / std::tan(alpha), 2))));
    s.half_angle_deg = psi[i] * 180 / pi;
    const v3 ns = unit(sub(nb, mul(dot(nb, k), k)));
    const v3 ks = cross(k, ns);
    const v3 n1 = unit(add(mul(std::cos(psi[i]), ns), mul(std::sin(psi[i]), ks)));
    const v3 n2 = unit(sub(mul(std::cos(psi[i]), ns), mul(std::sin(psi[i]), ks)));
    apex[i] = to2(sub(g.position[i], g.position[0]));
    axis[i] = to2(ns);
    dir[i] = {to2(n1), to2(n2)};
  }
  if (!all) {
    out.failed_step = 1;
    return out;
  }
  out.verdict = true;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, kk = (i + 2) % 3;
    // Step 3: intersections of the boundary rays of sectors i and j.
    std::vector<std::array<double, 2>> pts;
    for (int x = 0; x < 2; ++x)
      for (int y = 0; y < 2; ++y) {
        const auto& a = dir[i][x];
        const auto& b = dir[j][y];
        const double den = a[0] * b[1] - a[1] * b[0];
        if (std::abs(den) < eps) continue;  // parallel
        const double ex = apex[j][0] - apex[i][0], ey = apex[j][1] - apex[i][1];
        const double t = (ex * b[1] - ey * b[0]) / den, u = (ex * a[1] - ey * a[0]) / den;
        if (t < -eps || u < -eps) continue;  // the rays do not reach each other
        const std::array<double, 2> p = {apex[i][0] + t * a[0], apex[i][1] + t * a[1]};
        bool dup = false;
        for (const auto& q : pts) dup = dup || std::hypot(p[0] - q[0], p[1] - q[1]) < eps;
        if (!dup) pts.push_back(p);
      }
    // Step 4: against the third sector by the angle to its axis.
    permutation pm;
    pm.i = i + 1;
    pm.j = j + 1;
    pm.k = kk + 1;
    for (const auto& p : pts) {
      const double vx = p[0] - apex[kk][0], vy = p[1] - apex[kk][1], vn = std::hypot(vx, vy);
      if (vn < eps) {
        ++pm.boundary;  // the apex itself
        continue;
      }
      const double phi = std::acos(std::max(-1.0, std::min(1.0, (vx * axis[kk][0] + vy * axis[kk][1]) / vn)));
      if (std::abs(phi - psi[kk]) <= eps) ++pm.boundary;
      else if (phi < psi[kk]) ++pm.inside;
      else ++pm.outside;
    }
    pm.satisfied = pm.inside >= 1 || pm.boundary >= 3;
    out.verdict = out.verdict && pm.satisfied;
    out.permutations.push_back(pm);
  }
  if (!out.verdict) out.failed_step = 4;
  return out;
}

}  // namespace concur::float_reference
