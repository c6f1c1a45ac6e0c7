#include "concur/polygon.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>

#include "cgal_core_report.hpp"
#include "internal.hpp"
#include "polygon_detail.hpp"

namespace concur {

const char* to_string(polygon_kind k) {
  switch (k) {
    case polygon_kind::empty: return "empty";
    case polygon_kind::point: return "point";
    case polygon_kind::segment: return "segment";
    case polygon_kind::polygon: return "polygon";
  }
  return "?";
}

namespace detail {
namespace {


}  // namespace

std::array<double, 2> approximate(const prepared& pr, const vertex& v) {
  homogeneous_point<interval> p;
  {
    const upward_rounding guard;
    p = point_of(pr.interval_frame(), v);
  }
  return approximate(pr, v, p);
}

std::array<double, 2> approximate(const prepared& pr, const vertex& v, const homogeneous_point<interval>& p) {
  std::array<double, 2> r;
  bool tight;
  {
    const upward_rounding guard;  // no switch inside intersect's scope
    const interval x = p.x / p.w, y = p.y / p.w;
    r = {midpoint(x), midpoint(y)};
    // Nearly parallel lines make the quotient's interval wide: then evaluate
    // the exact construction in high precision instead.
    tight = std::isfinite(r[0]) && std::isfinite(r[1]) &&
            x.sup() - x.inf() <= 1e-12 * (std::abs(r[0]) + std::abs(r[1]) + 1e-300) &&
            y.sup() - y.inf() <= 1e-12 * (std::abs(r[0]) + std::abs(r[1]) + 1e-300);
  }
  if (tight) return r;
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);  // MPFR below, maybe inside an upward_scope
  const auto e = point_of(pr.exact_frame(), v);
  const long shift = -pr.apex_exponent();  // to the interval frame's scale
  return {approx_ratio(e.x, e.w, shift), approx_ratio(e.y, e.w, shift)};
}

const std::vector<hp_line>& sector_lines() {
  static const std::vector<hp_line> lines = [] {
    std::vector<hp_line> l;
    for (int i = 0; i < 3; ++i) {
      l.push_back({hp_line::sector_minus, i});
      l.push_back({hp_line::sector_plus, i});
    }
    return l;
  }();
  return lines;
}

const std::vector<hp_line>& sector_and_edge_lines() {
  static const std::vector<hp_line> lines = [] {
    auto l = sector_lines();
    for (int i = 0; i < 3; ++i) l.push_back({hp_line::edge, i});
    return l;
  }();
  return lines;
}

region intersect(const prepared& pr, const std::vector<hp_line>& lines, bool may_be_unbounded, const region* inner) {
  const prepared::upward_scope upward(pr);  // lazily; approximate() sets its own mode for MPFR
  region out;
  const std::size_t n = lines.size();
  out.vertices.reserve(8);
  constexpr std::size_t most = 9;  // the quick tests' arrays (T and T ∩ triangle have 6 and 9 lines)
  const bool quick_ok = pr.filter_ok() && n <= most;
  const frame<filtered>& ff = pr.filter_frame();
  // Filter points of the vertices kept, for cheap distinctness tests, and
  // each vertex's point in the other frames once it is needed.
  std::vector<homogeneous_point<filtered>> kept_points;
  kept_points.reserve(8);
  // (Allocated on the first fallback: most vertices never need one.)
  using point_cache = std::unique_ptr<per_frame<homogeneous_point>>;
  std::vector<point_cache> kept_cache;
  kept_cache.reserve(8);
  auto cached_point = [](point_cache& cache, const vertex& v, const auto& f) -> const auto& {
    using F = std::decay_t<decltype(f.apex[0].x)>;
    if (!cache) cache = std::make_unique<per_frame<homogeneous_point>>();
    return cache->template get<F>([&] { return point_of(f, v); });
  };
  // Apexes judged so far: 1 a vertex, -1 not (0 not yet).
  std::array<int, 3> apex_state{};
  // A vertex known to satisfy the non-edge lines: keep it if it satisfies the
  // edges too (see `inner`).
  if (inner)
    for (const vertex& v : inner->vertices) {
      const int tie_before = pr.take_tie();
      const int sign_w = v.apex >= 0 ? 1 : pr.sign([&](const auto& f) {
        return cross(direction(f, v.a), direction(f, v.b));
      });
      const homogeneous_point<filtered> fp = quick_ok ? point_of(ff, v) : homogeneous_point<filtered>{};
      point_cache v_cache;
      bool feasible = true;
      for (std::size_t ih = 0; ih < n && feasible; ++ih) {
        const hp_line& h = lines[ih];
        if (h.kind != hp_line::edge || (v.apex >= 0 && passes_through(h, v.apex))) continue;
        int s = 2;
        if (quick_ok) {  // W cross(d_h, P / W - r_h), times sign(W)
          const vec2<filtered> dh = direction(ff, h);
          s = filtered_sign(dh.x * fp.y - dh.y * fp.x - fp.w * cross(dh, ff.apex[h.apex]));
          if (s != 1 && s != -1) s = 2;  // exact zeros: the full sign reports the tie
          else if (v.apex < 0) s *= sign_w;
        }
        if (s == 2) s = sign_w * pr.sign([&](const auto& f) { return side(f, cached_point(v_cache, v, f), h); });
        feasible = s >= 0;
      }
      pr.take_tie();
      pr.restore_tie(tie_before);
      if (v.apex >= 0) apex_state[static_cast<std::size_t>(v.apex)] = feasible ? 1 : -1;
      if (feasible) {  // distinct already; its approximation kept
        out.vertices.push_back(v);
        kept_points.push_back(fp);
        kept_cache.push_back(std::move(v_cache));
      }
    }
  // Each line's direction and constant cross(d_h, r_h), once, in the filter
  // (and in intervals when the filter leaves a side open): the side of a
  // point P / W is cross(d_h, P) - W cross(d_h, r_h).
  std::array<vec2<filtered>, most> line_dir;
  std::array<filtered, most> line_const;
  if (quick_ok)
    for (std::size_t ih = 0; ih < n; ++ih) {
      line_dir[ih] = direction(ff, lines[ih]);
      line_const[ih] = cross(line_dir[ih], ff.apex[lines[ih].apex]);
    }
  std::optional<std::pair<std::array<vec2<interval>, most>, std::array<interval, most>>> interval_lines;
  auto interval_line = [&](std::size_t ih) -> std::pair<const vec2<interval>&, const interval&> {
    if (!interval_lines) {
      pr.ensure_upward();
      interval_lines.emplace();
      for (std::size_t t = 0; t < n; ++t) {
        interval_lines->first[t] = direction(pr.interval_frame(), lines[t]);
        interval_lines->second[t] = cross(interval_lines->first[t], pr.interval_frame().apex[lines[t].apex]);
      }
    }
    return {interval_lines->first[ih], interval_lines->second[ih]};
  };
  // Every vertex of the (line-free) intersection is the crossing of two
  // non-parallel boundary lines lying in every half-plane; conversely such a
  // crossing is a vertex.  A non-empty line-free convex set has a vertex.
  for (std::size_t ia = 0; ia < n; ++ia)
    for (std::size_t ib = ia + 1; ib < n; ++ib) {
      const hp_line &a = lines[ia], &b = lines[ib];
      // Two non-edge lines cross at a vertex of `inner` or nowhere useful: a
      // point of the inner set on two of its non-parallel lines is its vertex.
      if (inner && a.kind != hp_line::edge && b.kind != hp_line::edge) continue;
      // An apex is the crossing of every two lines through it: judged once.
      const int apex = shared_apex(a, b);
      if (apex >= 0 && apex_state[static_cast<std::size_t>(apex)] != 0) continue;
      // Parallel and duplicate tests are about coincident structure, not the
      // kind: they do not count towards the tie level.
      int sw = quick_ok ? filtered_sign(cross(line_dir[ia], line_dir[ib])) : 2;
      if (sw != 1 && sw != -1) {
        const int tie_before = pr.take_tie();
        sw = pr.sign([&](const auto& f) { return cross(direction(f, a), direction(f, b)); });
        pr.take_tie();
        pr.restore_tie(tie_before);
      }
      if (sw == 0) continue;
      vertex c{a, b, apex, {0, 0}};
      const int sign_w = c.apex >= 0 ? 1 : sw;
      // The sides of c against the other half-planes: the point once for all
      // of them (the same polynomials as side()) in the filter, then in
      // intervals, and the full filtered-exact sign only for those neither
      // settles.  Exact zeros are the full sign's to report (tie level).
      // point_of(ff, c), with the lines' data at hand.
      homogeneous_point<filtered> fp;
      if (quick_ok && c.apex >= 0) {
        fp = {ff.apex[c.apex].x, ff.apex[c.apex].y, filtered{1, 1, 0}};
      } else if (quick_ok) {
        fp = crossing(ff.apex[a.apex], line_dir[ia], ff.apex[b.apex], line_dir[ib]);
      }
      std::optional<homogeneous_point<interval>> ip;
      auto interval_point = [&]() -> const homogeneous_point<interval>& {  // point_of in intervals, once
        if (!ip) {
          pr.ensure_upward();
          const frame<interval>& fi = pr.interval_frame();
          if (c.apex >= 0) {
            ip = homogeneous_point<interval>{fi.apex[c.apex].x, fi.apex[c.apex].y, interval(1)};
          } else {
            ip = crossing(fi.apex[a.apex], direction(fi, a), fi.apex[b.apex], direction(fi, b));
          }
        }
        return *ip;
      };
      point_cache c_cache;  // c's point in each frame a sign falls back to, once
      bool feasible = true;
      for (std::size_t ih = 0; ih < n && feasible; ++ih) {
        const hp_line& h = lines[ih];
        if (ih == ia || ih == ib || (c.apex >= 0 && passes_through(h, c.apex))) continue;  // on its line
        int s = 2;
        bool point_zero = false;  // an enclosure was exactly 0
        if (quick_ok) {
          const vec2<filtered>& dh = line_dir[ih];
          s = filtered_sign(dh.x * fp.y - dh.y * fp.x - fp.w * line_const[ih]);
          if (s == 0) {
            point_zero = true;
            s = 2;
          }
          if (s == 2 && !point_zero) {
            const homogeneous_point<interval>& q = interval_point();
            const auto [dh_i, const_i] = interval_line(ih);
            s = interval_sign(dh_i.x * q.y - dh_i.y * q.x - q.w * const_i);
            if (s == 0) {
              point_zero = true;
              s = 2;
            }
          }
        }
        if (s == 2) s = pr.sign([&](const auto& f) { return side(f, cached_point(c_cache, c, f), h); });
        feasible = sign_w * s >= 0;
      }
      if (apex >= 0) apex_state[static_cast<std::size_t>(apex)] = feasible ? 1 : -1;
      if (!feasible) continue;
      const int tie_kept = pr.take_tie();
      bool seen = false;
      for (std::size_t vi = 0; vi < out.vertices.size(); ++vi) {
        const vertex& v = out.vertices[vi];
        if (c.apex >= 0 && v.apex == c.apex) {
          seen = true;
          break;
        }
        if (quick_ok) {  // distinct when the filter proves a coordinate difference non-zero
          const auto& q = kept_points[vi];
          const int qx = filtered_sign(fp.x * q.w - q.x * fp.w), qy = filtered_sign(fp.y * q.w - q.y * fp.w);
          if (qx == 1 || qx == -1 || qy == 1 || qy == -1) continue;
        }
        auto same_coordinate = [&](bool y) {
          return pr.sign([&](const auto& f) {
                   const auto& p = cached_point(c_cache, c, f);
                   const auto& q = cached_point(kept_cache[vi], v, f);
                   return y ? p.y * q.w - q.y * p.w : p.x * q.w - q.x * p.w;
                 }) == 0;
        };
        if (same_coordinate(false) && same_coordinate(true)) {
          seen = true;
          break;
        }
      }
      pr.take_tie();
      pr.restore_tie(tie_kept);
      if (!seen) {
        c.approx = approximate(pr, c, interval_point());
        out.vertices.push_back(c);
        kept_points.push_back(fp);
        kept_cache.push_back(std::move(c_cache));
      }
    }
  if (out.vertices.empty()) return out;

  // Recession cone: the sector directions lying in all three direction cones.
  int recession_dim = 0;
  std::optional<std::pair<int, int>> ray;  // (contact, side) of one recession direction
  if (may_be_unbounded) {
    std::vector<std::pair<int, int>> members;
    for (int i = 0; i < 3; ++i)
      for (int sd = 0; sd < 2; ++sd) {
        bool in_all = true;
        for (int k = 0; k < 3 && in_all; ++k) {
          if (k == i) continue;  // d_i+- bounds its own closed cone
          in_all = pr.sign(cross(ff.dir[k][minus], ff.dir[i][sd]),
                           [&](const auto& f) { return cross(f.dir[k][minus], f.dir[i][sd]); }) >= 0 &&
                   pr.sign(cross(ff.dir[i][sd], ff.dir[k][plus]),
                           [&](const auto& f) { return cross(f.dir[i][sd], f.dir[k][plus]); }) >= 0;
        }
        if (in_all) members.push_back({i, sd});
      }
    if (!members.empty()) {
      recession_dim = 1;
      ray = members.front();
      for (const auto& m : members)
        if (pr.sign([&](const auto& f) { return cross(f.dir[ray->first][ray->second], f.dir[m.first][m.second]); }) != 0)
          recession_dim = 2;
    }
  }

  // Affine dimension of the vertices.
  const vertex& v0 = out.vertices[0];
  int affine_dim = out.vertices.size() > 1 ? 1 : 0;
  if (out.vertices.size() > 2) {
    const vertex& v1 = out.vertices[1];
    for (std::size_t t = 2; t < out.vertices.size() && affine_dim < 2; ++t) {
      const vertex& v2 = out.vertices[t];
      const int s = pr.sign([&](const auto& f) {
        const auto p = point_of(f, v0), q = point_of(f, v1), r = point_of(f, v2);
        return p.x * (q.y * r.w - q.w * r.y) - p.y * (q.x * r.w - q.w * r.x) + p.w * (q.x * r.y - q.y * r.x);
      });
      if (s != 0) affine_dim = 2;
    }
  }

  out.bounded = recession_dim == 0;
  if (recession_dim == 2 || affine_dim == 2) {
    out.kind = polygon_kind::polygon;
  } else if (recession_dim == 0) {
    out.kind = affine_dim == 0 ? polygon_kind::point : polygon_kind::segment;
  } else if (affine_dim == 0) {
    out.kind = polygon_kind::segment;  // a ray
  } else {
    // Collinear vertices plus a ray: a ray iff the ray runs along their line.
    const vertex& v1 = out.vertices[1];
    const int s = pr.sign([&](const auto& f) {
      const auto p = point_of(f, v0), q = point_of(f, v1);
      const vec2<std::decay_t<decltype(p.w)>> along{q.x * p.w - p.x * q.w, q.y * p.w - p.y * q.w};
      return cross(along, f.dir[ray->first][ray->second]);
    });
    out.kind = s == 0 ? polygon_kind::segment : polygon_kind::polygon;
  }
  return out;
}

namespace {

/// Writes a line's name (L1-, L2+, edge C1C2) at `out`, returns its end: no
/// string operations, this runs for every judged grasp.
char* line_name(char* out, const hp_line& l) {
  const char c = static_cast<char>('1' + l.apex);
  if (l.kind == hp_line::edge) {
    for (const char* p = "edge C"; *p; ++p) *out++ = *p;
    *out++ = c;
    *out++ = 'C';
    *out++ = static_cast<char>('1' + (l.apex + 1) % 3);
    return out;
  }
  *out++ = 'L';
  *out++ = c;
  *out++ = l.kind == hp_line::sector_minus ? '-' : '+';
  return out;
}

void append_vertex_name(std::string& s, const vertex& v) {
  char buf[32];  // "edge C1C2 x edge C2C3" is the longest
  char* end = buf;
  if (v.apex >= 0) {
    for (const char* p = "apex C"; *p; ++p) *end++ = *p;
    *end++ = static_cast<char>('1' + v.apex);
  } else {
    end = line_name(end, v.a);
    for (const char* p = " x "; *p; ++p) *end++ = *p;
    end = line_name(end, v.b);
  }
  s.append(buf, static_cast<std::size_t>(end - buf));
}

/// Upper bound of alpha + beta for p - r_i = alpha d_i- + beta d_i+ over the vertices.
double reach(const prepared& pr, int i, const std::vector<vertex>& vs) {
  double ub = 0;
  for (const vertex& v : vs) {
    auto value = [&](const auto& f) {
      const auto p = point_of(f, v);
      const vec2<std::decay_t<decltype(p.w)>> rel{p.x - p.w * f.apex[i].x, p.y - p.w * f.apex[i].y};
      const auto num = cross(rel, f.dir[i][plus]) + cross(f.dir[i][minus], rel);
      return num / (p.w * cross(f.dir[i][minus], f.dir[i][plus]));
    };
    double hi;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      hi = value(pr.interval_frame()).sup();
    }
    if (!std::isfinite(hi)) return HUGE_VAL;
    ub = std::max(ub, hi);
  }
  return ub;
}

double shoelace(const std::vector<std::array<double, 2>>& pts) {
  double twice = 0;
  for (std::size_t t = 0; t < pts.size(); ++t) {
    const auto& p = pts[t];
    const auto& q = pts[(t + 1) % pts.size()];
    twice += p[0] * q[1] - p[1] * q[0];
  }
  return std::abs(twice) / 2;
}

/// Keeps the CGAL vertices that are vertices of T, not of the clipping: a
/// vertex of T has alpha + beta <= reach_i < lambda_i / 2 for every sector,
/// a clipping vertex has alpha + beta = lambda_i for one; the gap is far
/// beyond the error of the double approximations.
std::vector<std::array<double, 2>> drop_clipping(const prepared& pr, const std::vector<std::array<double, 2>>& vs,
                                                 const std::array<double, 3>& lambda) {
  std::vector<std::array<double, 2>> out;
  const auto& f = pr.interval_frame();
  for (const auto& v : vs) {
    bool clipped = false;
    for (int i = 0; i < 3 && !clipped; ++i) {
      const double rx = v[0] - midpoint(f.apex[i].x), ry = v[1] - midpoint(f.apex[i].y);
      const double mx = midpoint(f.dir[i][minus].x), my = midpoint(f.dir[i][minus].y);
      const double px = midpoint(f.dir[i][plus].x), py = midpoint(f.dir[i][plus].y);
      const double reach = ((rx * py - ry * px) + (mx * ry - my * rx)) / (mx * py - my * px);
      clipped = reach > 0.75 * lambda[i];
    }
    if (!clipped) out.push_back(v);
  }
  return out;
}

polygon_result to_result(const prepared& pr, const region& r, const std::vector<std::array<double, 2>>* ordered) {
  const int a = static_cast<int>(pr.apex_exponent());  // coordinates are in the interval frame's scale
  polygon_result out;
  out.kind = r.kind;
  out.bounded = r.bounded;
  std::vector<std::array<double, 2>> pts;
  if (ordered) {
    pts = *ordered;  // CGAL's counter-clockwise boundary
  } else {
    // The exact vertices, approximated, in angular order about their centroid
    // from angle -pi up (by a pseudo-angle in (-2, 2] that increases with the
    // angle, computed once each).
    double cx = 0, cy = 0;
    for (const vertex& v : r.vertices) {
      cx += v.approx[0] / static_cast<double>(r.vertices.size());
      cy += v.approx[1] / static_cast<double>(r.vertices.size());
    }
    std::vector<std::pair<double, std::array<double, 2>>> keyed;
    keyed.reserve(r.vertices.size());
    for (const vertex& v : r.vertices) {
      const double dx = v.approx[0] - cx, dy = v.approx[1] - cy, l1 = std::abs(dx) + std::abs(dy);
      const double t = l1 > 0 ? dy / l1 : 0;  // sin-like in [-1, 1]
      const double key = dx >= 0 ? t : (t >= 0 ? 2 - t : -2 - t);
      keyed.push_back({key, v.approx});
    }
    std::sort(keyed.begin(), keyed.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
    pts.reserve(keyed.size());
    for (const auto& k : keyed) pts.push_back(k.second);
  }
  out.vertices.reserve(pts.size());
  for (const auto& p : pts) out.vertices.push_back(pr.approx_3d(p[0], p[1], a));
  if (r.kind == polygon_kind::polygon && r.bounded) out.area = pr.approx_area(shoelace(pts), 2 * a);
  return out;
}

/// A string built with <<, without a stream's locale machinery (this runs
/// for every judged grasp).
struct text {
  std::string s;
  text& operator<<(const std::string& x) {
    s += x;
    return *this;
  }
  text& operator<<(const char* x) {
    s += x;
    return *this;
  }
  text& operator<<(char x) {
    s += x;
    return *this;
  }
  template <class I, class = std::enable_if_t<std::is_integral_v<I>>>
  text& operator<<(I x) {
    if (x >= 0 && x < 10) s += static_cast<char>('0' + x);
    else s += std::to_string(x);
    return *this;
  }
};

cross_check_result explain(const criterion_result& crit, const region& t, const prepared& pr) {
  cross_check_result cc;
  const bool exists = t.kind == polygon_kind::polygon;
  cc.agree = crit.verdict == exists;
  text os;
  if (crit.failed_step == 1) {
    os << "a sector is missing (";
    bool first = true;
    for (int i = 0; i < 3; ++i)
      if (!pr.sector(i).exists) {
        os << (first ? "" : ", ") << "S" << i + 1 << (pr.sector(i).tangent ? " tangent" : " absent");
        first = false;
      }
    os << "): the criterion fails at Step 1 and the polygon is empty";
    cc.reason = os.s;
    return cc;
  }
  std::string vertices;
  vertices.reserve(24 * t.vertices.size());
  for (const vertex& v : t.vertices) {
    if (!vertices.empty()) vertices += ", ";
    append_vertex_name(vertices, v);
  }
  os.s.reserve(160 + vertices.size());
  if (crit.verdict) {
    if (exists)
      os << "criterion TRUE and the polygon is 2-dimensional (" << (t.bounded ? "bounded" : "unbounded")
         << ", vertices " << vertices << ")";
    else
      os << "criterion TRUE but the polygon is " << to_string(t.kind)
         << ": the criterion's soundness is violated (please report this grasp)";
    cc.reason = os.s;
    return cc;
  }
  const permutation_result* failed = nullptr;
  for (const auto& p : crit.permutations)
    if (!p.satisfied) {
      failed = &p;
      break;
    }
  os << "criterion FALSE at (" << failed->i << "," << failed->j << "," << failed->k << "): no point of P_" << failed->i
     << failed->j << " strictly inside S" << failed->k << " and " << failed->boundary << " on its boundary";
  if (!exists) {
    os << "; the polygon is " << to_string(t.kind);
    if (!t.vertices.empty()) os << " (vertices " << vertices << ")";
    cc.reason = os.s;
    return cc;
  }
  // Disagreement: the polygon exists.  Say which vertices the permutation saw.
  const int i = failed->i - 1, j = failed->j - 1;
  int from_pair = 0, apexes = 0;
  for (const vertex& v : t.vertices) {
    const int sa = v.a.apex, sb = v.b.apex;
    if (v.apex >= 0) ++apexes;
    else if ((sa == i && sb == j) || (sa == j && sb == i)) ++from_pair;
  }
  os << ", yet the polygon is 2-dimensional (" << (t.bounded ? "bounded" : "unbounded") << ", vertices " << vertices
     << "): ";
  if (from_pair == 0)
    os << "none of its vertices is a crossing of the boundaries of S" << i + 1 << " and S" << j + 1
       << ", so the points P_" << i + 1 << j + 1 << " the criterion inspects are not vertices of it";
  else
    os << from_pair << " of its vertices are crossings of S" << i + 1 << " and S" << j + 1 << " lying on the boundary of S"
       << failed->k << ", which the criterion counts as boundary points, not inside";
  if (apexes > 0) os << "; " << apexes << " vertex" << (apexes > 1 ? "es are apexes" : " is an apex");
  cc.reason = os.s;
  return cc;
}

}  // namespace

polygon_analysis polygons_of(const prepared& pr, const criterion_result& crit, bool boolean_polygon) {
  polygon_analysis out;
  if (!pr.all_sectors_exist()) {
    out.cross_check = explain(crit, region{}, pr);
    return out;
  }
  pr.take_tie();
  const region t = intersect(pr, sector_lines(), true);
  out.concurrent_tie = pr.take_tie();
  const region e = t.kind == polygon_kind::empty ? region{} : intersect(pr, sector_and_edge_lines(), false, &t);
  std::optional<std::vector<std::array<double, 2>>> boundary;
  if (t.kind == polygon_kind::polygon && boolean_polygon) {
    // Clip each sector to the triangle (r_i, r_i + lambda d-, r_i + lambda d+),
    // lambda beyond every vertex of T (docs/polygon.md), and intersect them.
    std::array<double, 3> lambda;
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
      lambda[i] = std::exp2(std::ceil(std::log2(2 * reach(pr, i, t.vertices) + 1)));
      // Beyond 2^200 (sectors of nearly 180 degrees) the lazy kernel's double
      // approximations would overflow in its predicates: use the exact
      // vertices instead (found by fuzzing).
      finite = finite && std::isfinite(lambda[i]) && lambda[i] <= 0x1p200;
    }
    if (finite && cgal_frame_fits(pr)) {
      try {
        const cgal_region g = cgal_intersection(pr, lambda, false);
        assert(g.nonempty);  // T is 2-dimensional: a regularised intersection keeps it
        boundary = drop_clipping(pr, g.vertices, lambda);
        assert(boundary->size() == t.vertices.size());
        if (boundary->size() != t.vertices.size()) boundary.reset();  // never expected: use the exact vertices
      } catch (const cgal_core_failure&) {
        boundary.reset();  // CORE could not go on (src/cgal_core_quiet.hpp): the exact vertices
      }
    }
  }
  out.concurrent = to_result(pr, t, boundary ? &*boundary : nullptr);
  out.equilibrium = to_result(pr, e, nullptr);
  out.cross_check = explain(crit, t, pr);
  return out;
}

}  // namespace detail

polygon_analysis analyse_polygons(const grasp& g) {
  const detail::prepared p(g);
  return detail::polygons_of(p, detail::criterion_of(p));
}

}  // namespace concur
