// The float reference: the paper's algorithm in doubles, trigonometry and an
// epsilon, written the way a careful user would.  The one place in concur
// where the paper's tolerance lives; nothing here is exact.
#include "concur/float_reference.hpp"

#include <algorithm>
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

using v2 = std::array<double, 2>;
double cr(const v2& a, const v2& b) { return a[0] * b[1] - a[1] * b[0]; }

struct half_plane {
  v2 p, d;  // {x : cross(d, x - p) >= 0}
};

/// Vertex enumeration of an intersection of half-planes, with tolerance eps
/// (data are scaled to unit size).  `rays` are the candidate recession
/// directions with the cones they must lie in, or empty for a bounded set.
region intersect(const std::vector<half_plane>& hs, const std::vector<v2>& rays,
                 const std::vector<std::array<v2, 2>>& cones, double eps) {
  region out;
  std::vector<v2> vs;
  for (std::size_t a = 0; a < hs.size(); ++a)
    for (std::size_t b = a + 1; b < hs.size(); ++b) {
      const double den = cr(hs[a].d, hs[b].d);
      if (std::abs(den) < eps) continue;
      const v2 e = {hs[b].p[0] - hs[a].p[0], hs[b].p[1] - hs[a].p[1]};
      const double t = cr(e, hs[b].d) / den;
      const v2 x = {hs[a].p[0] + t * hs[a].d[0], hs[a].p[1] + t * hs[a].d[1]};
      bool in = true;
      for (const auto& h : hs) in = in && cr(h.d, {x[0] - h.p[0], x[1] - h.p[1]}) >= -eps;
      bool dup = false;
      for (const auto& q : vs) dup = dup || std::hypot(x[0] - q[0], x[1] - q[1]) < eps;
      if (in && !dup) vs.push_back(x);
    }
  if (vs.empty()) return out;
  std::vector<v2> rec;
  for (const auto& r : rays) {
    bool in = true;
    for (const auto& c : cones) in = in && cr(c[0], r) >= -eps && cr(r, c[1]) >= -eps;
    if (in) rec.push_back(r);
  }
  int rdim = rec.empty() ? 0 : 1;
  for (const auto& r : rec) rdim = std::abs(cr(rec[0], r)) > eps ? 2 : rdim;
  int adim = vs.size() > 1 ? 1 : 0;
  for (std::size_t t = 2; t < vs.size(); ++t)
    if (std::abs(cr({vs[1][0] - vs[0][0], vs[1][1] - vs[0][1]}, {vs[t][0] - vs[0][0], vs[t][1] - vs[0][1]})) > eps)
      adim = 2;
  out.bounded = rdim == 0;
  if (rdim == 2 || adim == 2) out.kind = polygon_kind::polygon;
  else if (rdim == 0) out.kind = adim == 0 ? polygon_kind::point : polygon_kind::segment;
  else if (adim == 0) out.kind = polygon_kind::segment;
  else {
    const v2 along = {vs[1][0] - vs[0][0], vs[1][1] - vs[0][1]};
    out.kind = std::abs(cr(along, rec[0])) / std::hypot(along[0], along[1]) > eps ? polygon_kind::polygon
                                                                                   : polygon_kind::segment;
  }
  double cx = 0, cy = 0;
  for (const auto& v : vs) {
    cx += v[0] / static_cast<double>(vs.size());
    cy += v[1] / static_cast<double>(vs.size());
  }
  std::sort(vs.begin(), vs.end(), [&](const v2& a, const v2& b) {
    return std::atan2(a[1] - cy, a[0] - cx) < std::atan2(b[1] - cy, b[0] - cx);
  });
  if (out.kind == polygon_kind::polygon && out.bounded) {
    double twice = 0;
    for (std::size_t t = 0; t < vs.size(); ++t) twice += cr(vs[t], vs[(t + 1) % vs.size()]);
    out.area = std::abs(twice) / 2;
  }
  for (const auto& v : vs) out.vertices.push_back({v[0], v[1], 0});  // mapped to 3D by the caller
  return out;
}

/// A pyramid's wedge in the plane of unit normal k, the way float code does
/// it: edges within eps of the plane count as in it; the crossings of the
/// faces' pairs and the edges in the plane, and the two extreme of them
/// (by the angle about k).  False when the plane misses the interior.
bool pyramid_wedge(const std::vector<v3>& edges, const v3& k, double eps, v3& cw, v3& ccw) {
  std::vector<v3> e;
  std::vector<double> c;
  bool pos = false, neg = false;
  for (const v3& x : edges) {
    e.push_back(unit(x));
    c.push_back(dot(e.back(), k));
    pos = pos || c.back() > eps;
    neg = neg || c.back() < -eps;
  }
  if (!(pos && neg)) return false;
  std::vector<v3> cand;
  for (std::size_t j = 0; j < e.size(); ++j)
    if (std::abs(c[j]) <= eps) cand.push_back(unit(sub(e[j], mul(c[j], k))));
  for (std::size_t a = 0; a < e.size(); ++a)
    for (std::size_t b = 0; b < e.size(); ++b)
      if (c[a] > eps && c[b] < -eps) cand.push_back(unit(sub(mul(c[a], e[b]), mul(c[b], e[a]))));
  cw = ccw = cand[0];
  for (const v3& x : cand) {
    if (dot(cross(ccw, x), k) > 0) ccw = x;
    if (dot(cross(x, cw), k) > 0) cw = x;
  }
  return dot(cross(cw, ccw), k) > eps;
}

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
    v3 ns, n1, n2;  // the sector's axis and its counter-clockwise and clockwise boundaries
    if (!g.edges[i].empty()) {  // Step 1 under the pyramid model: the wedge
      if (!pyramid_wedge(g.edges[i], k, eps, n2, n1)) {
        all = false;
        continue;
      }
      ns = unit(add(n1, n2));
      psi[i] = std::acos(std::max(-1.0, std::min(1.0, dot(n1, n2)))) / 2;
    } else {
      if (!(delta < alpha)) {  // Step 1
        all = false;
        continue;
      }
      if (opt.formula == half_angle_formula::corrected)
        psi[i] = std::acos(std::min(1.0, std::cos(alpha) / std::cos(delta)));
      else
        psi[i] = std::asin(std::sqrt(std::max(0.0, 1 - std::pow(std::tan(delta) / std::tan(alpha), 2))));
      ns = unit(sub(nb, mul(dot(nb, k), k)));
      const v3 ks = cross(k, ns);
      n1 = unit(add(mul(std::cos(psi[i]), ns), mul(std::sin(psi[i]), ks)));
      n2 = unit(sub(mul(std::cos(psi[i]), ns), mul(std::sin(psi[i]), ks)));
    }
    s.exists = true;
    s.half_angle_deg = psi[i] * 180 / pi;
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

  // The concurrent and equilibrium polygons, on data scaled to unit size.
  double size = 0;
  for (const auto& a : apex) size = std::max(size, std::hypot(a[0], a[1]));
  auto unit_pt = [&](const v2& p) { return v2{p[0] / size, p[1] / size}; };
  std::vector<half_plane> hs;
  std::vector<v2> rays;
  std::vector<std::array<v2, 2>> cones;
  for (int i = 0; i < 3; ++i) {
    const v2& dp = dir[i][0];  // n_i1: the counter-clockwise boundary (d+)
    const v2& dm = dir[i][1];  // n_i2: d-
    hs.push_back({unit_pt(apex[i]), dm});
    hs.push_back({unit_pt(apex[i]), {-dp[0], -dp[1]}});
    rays.push_back(dm);
    rays.push_back(dp);
    cones.push_back({dm, dp});
  }
  auto to3 = [&](region r) {
    for (auto& v : r.vertices) {
      const v3 x = add(g.position[0], add(mul(v[0] * size, e1), mul(v[1] * size, e2)));
      v = x;
    }
    if (r.area) *r.area *= size * size;
    return r;
  };
  out.polygon = to3(intersect(hs, rays, cones, eps));
  auto with_edges = hs;
  for (int i = 0; i < 3; ++i) {
    const v2 a = unit_pt(apex[i]), b = unit_pt(apex[(i + 1) % 3]);
    with_edges.push_back({a, {b[0] - a[0], b[1] - a[1]}});
  }
  out.equilibrium = out.polygon.kind == polygon_kind::empty ? region{} : to3(intersect(with_edges, {}, {}, eps));

  // Force closure: G a > 0 on the edge basis, by the extreme rays of {G a >= 0}.
  std::array<v2, 3> e = {unit_pt(apex[1]), unit_pt(apex[2]), unit_pt(apex[2])};
  const v2 e12 = e[0], e13 = e[1], e23 = {e[2][0] - e[0][0], e[2][1] - e[0][1]};
  const std::array<std::array<v2, 3>, 3> basis = {
      std::array<v2, 3>{e12, e13, v2{0, 0}}, std::array<v2, 3>{v2{-e12[0], -e12[1]}, v2{0, 0}, e23},
      std::array<v2, 3>{v2{0, 0}, v2{-e13[0], -e13[1]}, v2{-e23[0], -e23[1]}}};
  std::vector<v3> rows;
  for (int i = 0; i < 3; ++i) {
    v3 lo, hi;
    for (int t = 0; t < 3; ++t) {
      lo[t] = cr(dir[i][1], basis[i][t]);
      hi[t] = cr(basis[i][t], dir[i][0]);
    }
    rows.push_back(lo);
    rows.push_back(hi);
  }
  v3 w = {0, 0, 0};
  for (int m = 0; m < 6; ++m)
    for (int n = m + 1; n < 6; ++n) {
      const v3 c = cross(rows[m], rows[n]);
      if (norm(c) < eps) continue;
      bool pos = true, neg = true;
      for (int p = 0; p < 6; ++p) {
        if (p == m || p == n) continue;
        const double d = dot(rows[p], c) / norm(c);
        pos = pos && d >= -eps;
        neg = neg && d <= eps;
      }
      if (pos) w = add(w, unit(c));
      else if (neg) w = sub(w, unit(c));
    }
  bool fc = norm(w) > eps;
  for (const auto& r : rows) fc = fc && dot(r, w) > eps * norm(r) * norm(w);
  out.force_closure = fc;
  if (fc) {
    std::array<v3, 3> f;
    for (int d = 0; d < 3; ++d) {
      const double a12 = g.position[1][d] - g.position[0][d], a13 = g.position[2][d] - g.position[0][d],
                   a23 = g.position[2][d] - g.position[1][d];
      f[0][d] = w[0] * a12 + w[1] * a13;
      f[1][d] = -w[0] * a12 + w[2] * a23;
      f[2][d] = -w[1] * a13 - w[2] * a23;
    }
    const double big = std::max({norm(f[0]), norm(f[1]), norm(f[2])});
    for (auto& x : f) x = mul(1 / big, x);
    out.forces = f;
  }
  return out;
}

}  // namespace concur::float_reference
