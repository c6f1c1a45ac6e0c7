// draw(): one judgment pictured in its contact plane as SVG (docs/cli.md).
#include "concur/draw.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "judgment.hpp"

namespace concur {
namespace {

// ---------------------------------------------------------------------------
// Plane geometry in doubles, for the picture only.  The picture's frame is the
// exact layer's frame made isotropic: (x * stretch, y), a similarity image of
// the contact plane, counter-clockwise about K.

struct pt {
  double x = 0, y = 0;
};
pt operator+(pt a, pt b) { return {a.x + b.x, a.y + b.y}; }
pt operator-(pt a, pt b) { return {a.x - b.x, a.y - b.y}; }
pt operator*(double s, pt a) { return {s * a.x, s * a.y}; }
double cross(pt a, pt b) { return a.x * b.y - a.y * b.x; }
double norm(pt a) { return std::hypot(a.x, a.y); }
bool finite(pt a) { return std::isfinite(a.x) && std::isfinite(a.y); }
pt unit(pt a) {
  const double n = norm(a);
  return n > 0 && std::isfinite(n) ? (1 / n) * a : pt{};
}

/// Keeps the part of a convex polygon with cross(dir, p - a) >= 0
/// (Sutherland-Hodgman, one edge).
std::vector<pt> clip(const std::vector<pt>& poly, pt a, pt dir) {
  std::vector<pt> out;
  for (std::size_t t = 0; t < poly.size(); ++t) {
    const pt p = poly[t], q = poly[(t + 1) % poly.size()];
    const double sp = cross(dir, p - a), sq = cross(dir, q - a);
    if (sp >= 0) out.push_back(p);
    if ((sp >= 0) != (sq >= 0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
  }
  return out;
}

/// Sorts the vertices of a convex set counter-clockwise about their centroid.
void order_ccw(std::vector<pt>& v) {
  if (v.size() < 3) return;
  pt c;
  for (const pt& p : v) c = c + (1.0 / static_cast<double>(v.size())) * p;
  auto upper = [&](pt p) { return p.y > c.y || (p.y == c.y && p.x > c.x); };
  std::sort(v.begin(), v.end(), [&](pt p, pt q) {
    if (upper(p) != upper(q)) return upper(p);
    return cross(p - c, q - c) > 0;
  });
}

struct marker {
  pt p;
  int perm;  // 0, 1, 2: P_12, P_23, P_31
  location loc;
};

/// Everything the picture shows, in the picture's plane frame.
struct scene {
  std::array<pt, 3> apex;
  std::array<std::optional<std::array<pt, 2>>, 3> dir;  // unit d_i-, d_i+ of existing sectors
  std::array<std::optional<pt>, 3> tangent;             // the one ray of a tangent plane
  std::vector<pt> concurrent, equilibrium;              // finite vertices, counter-clockwise
  std::optional<pt> ray;                                // recession direction of a ray
  std::vector<marker> pij;
  std::array<pt, 3> force{};  // witness forces (when force-closure)
  std::optional<pt> meet;
};

/// An integer 2-vector as doubles with one common power-of-two scale.
pt scaled_pair(const std::array<mpz_class, 2>& z) {
  long e0 = 0, e1 = 0;
  const double m0 = mpz_get_d_2exp(&e0, z[0].get_mpz_t()), m1 = mpz_get_d_2exp(&e1, z[1].get_mpz_t());
  const long e = std::max(sgn(z[0]) ? e0 : e1, sgn(z[1]) ? e1 : e0);
  return {std::ldexp(m0, static_cast<int>(e0 - e)), std::ldexp(m1, static_cast<int>(e1 - e))};
}

scene build_scene(const detail::judgment& j) {
  using detail::hp_line;
  const detail::prepared& pr = j.pr;
  const judge_result& r = j.result;
  scene s;
  const double c = pr.embedding().stretch();
  const auto& f = pr.interval_frame();
  // Turn the picture so that its x axis is the object's x axis projected into
  // the plane (its y axis when x is nearly normal to the plane, else z): a
  // grasp in z = 0 is drawn in the object's own axes (seen from +K).
  const auto axes = pr.embedding().approx_axes();  // u / |u| and (K x u) / |K x u|
  pt turn{1, 0};
  for (int a = 0; a < 3; ++a) {
    const pt proj{axes[0][a], axes[1][a]};
    if (norm(proj) >= 0.5) {
      turn = unit(proj);
      break;
    }
  }
  auto rotate = [turn](pt p) { return pt{p.x * turn.x + p.y * turn.y, p.y * turn.x - p.x * turn.y}; };
  auto to_pic = [&](double x, double y) { return rotate(pt{x * c, y}); };
  for (int i = 0; i < 3; ++i) s.apex[i] = to_pic(detail::midpoint(f.apex[i].x), detail::midpoint(f.apex[i].y));
  for (int i = 0; i < 3; ++i) {
    const auto& se = pr.sector(i);
    if (se.exists) {
      std::array<pt, 2> d;
      for (int sd = 0; sd < 2; ++sd) d[sd] = unit(to_pic(detail::midpoint(f.dir[i][sd].x), detail::midpoint(f.dir[i][sd].y)));
      s.dir[i] = d;
    } else if (se.tangent) {
      const pt d = scaled_pair(pr.data().exact_sector(i).s);  // the one ray of a tangent plane
      s.tangent[i] = unit(to_pic(d.x, d.y));
    }
  }
  auto vertices_of = [&](const detail::region& reg) {
    std::vector<pt> out;
    for (const auto& v : reg.vertices) {
      const pt p = to_pic(v.approx[0], v.approx[1]);
      if (finite(p)) out.push_back(p);
    }
    order_ccw(out);
    return out;
  };
  if (pr.all_sectors_exist()) {
    const detail::region& t = j.regions.concurrent;
    s.concurrent = vertices_of(t);
    if (t.kind == polygon_kind::segment && !t.bounded) {
      // A ray: along the sector direction that lies best in all three cones.
      double best = -HUGE_VAL;
      for (int i = 0; i < 3; ++i)
        for (int sd = 0; sd < 2; ++sd) {
          const pt d = (*s.dir[i])[sd];
          double margin = HUGE_VAL;
          for (int k = 0; k < 3; ++k)
            if (k != i) margin = std::min({margin, cross((*s.dir[k])[0], d), cross(d, (*s.dir[k])[1])});
          if (margin > best) best = margin, s.ray = d;
        }
    }
    if (t.kind != polygon_kind::empty)
      s.equilibrium = vertices_of(j.regions.equilibrium);
    for (const auto& perm : r.criterion.permutations) {
      const int i = perm.i - 1, j = perm.j - 1;
      for (const auto& q : perm.points) {
        pt p;
        if (q.kind == pair_point::origin::apex_i) p = s.apex[i];
        else if (q.kind == pair_point::origin::apex_j) p = s.apex[j];
        else {
          auto line = [](int side, int apex) {
            return hp_line{side == 0 ? hp_line::sector_minus : hp_line::sector_plus, apex};
          };
          const detail::vertex v{line(q.side_i, i), line(q.side_j, j), -1, {0, 0}};
          const auto a = detail::approximate(pr, v);
          p = to_pic(a[0], a[1]);
        }
        if (finite(p)) s.pij.push_back({p, i, q.against_k});
      }
    }
  }
  if (r.forces.witness && r.forces.witness->forces_inside) {  // forces null: nothing to draw
    for (int i = 0; i < 3; ++i) {
      const auto& v = r.forces.witness->forces[i];
      s.force[i] = rotate({v[0] * axes[0][0] + v[1] * axes[0][1] + v[2] * axes[0][2],
                           v[0] * axes[1][0] + v[1] * axes[1][1] + v[2] * axes[1][2]});
    }
    if (r.forces.witness->meet == lines_meet::point) {
      const double den = cross(s.force[0], s.force[1]);
      const pt m = s.apex[0] + (cross(s.apex[1] - s.apex[0], s.force[1]) / den) * s.force[0];
      if (finite(m)) s.meet = m;
    }
  }
  return s;
}

// ---------------------------------------------------------------------------
// SVG writing.

std::string escape(const std::string& text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char ch = text[k];
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        // U+FFFE and U+FFFF (EF BF BE/BF) are no XML characters: U+FFFD instead.
        if (ch == '\xEF' && k + 2 < text.size() && text[k + 1] == '\xBF' && (text[k + 2] == '\xBE' || text[k + 2] == '\xBF')) {
          out += "\xEF\xBF\xBD";
          k += 2;
        } else {
          out += static_cast<unsigned char>(ch) < 0x20 ? ' ' : ch;
        }
    }
  }
  return out;
}

/// `v` with `precision` digits as printf's %.Nf (fixed) or %.Ng (general)
/// would write it in the C locale, whatever the host's locale (a Python
/// host may have set one with a decimal comma).
std::string format_c(double v, std::chars_format style, int precision) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, style, precision);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("?");
}

std::string num(double v) {
  // Pixels; anything far outside the picture is clamped (it is clipped anyway).
  v = std::isnan(v) ? 0.0 : std::max(-1e7, std::min(1e7, v));
  const std::string s = format_c(v == 0 ? 0.0 : v, std::chars_format::fixed, 2);
  return s == "-0.00" ? "0.00" : s;  // no "-0.00"
}

/// A labelled approximation in a title: 4 significant digits, C locale.
std::string four_digits(double v) { return format_c(v, std::chars_format::general, 4); }

/// Splits text into lines of at most `width` characters at spaces.
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

constexpr const char* sector_colour[3] = {"#2166ac", "#a6611a", "#01665e"};
constexpr const char* location_colour[3] = {"#1a9850", "#ffd700", "#d73027"};  // inside, boundary, outside
constexpr const char* location_name[3] = {"inside", "boundary", "outside"};
constexpr const char* polygon_fill = "#c2185b";
constexpr int plot_size = 720, plot_x = 10, plot_y = 112, legend_x = 750, width = 1080, height = 842;

/// The picture frame: plane coordinates to pixels (y up in the plane, down on screen).
struct view {
  pt centre;
  double scale = 1;  // pixels per plane unit
  pt px(pt p) const {
    return {plot_x + plot_size / 2.0 + scale * (p.x - centre.x), plot_y + plot_size / 2.0 - scale * (p.y - centre.y)};
  }
  double half() const { return plot_size / 2.0 / scale; }  // plane units from the centre to an edge
  std::vector<pt> box(double grow) const {
    const double h = half() * grow;
    return {{centre.x - h, centre.y - h}, {centre.x + h, centre.y - h}, {centre.x + h, centre.y + h}, {centre.x - h, centre.y + h}};
  }
};

std::string points_attr(const view& v, const std::vector<pt>& poly) {
  std::string out;
  for (const pt& p : poly) {
    const pt q = v.px(p);
    out += (out.empty() ? "" : " ") + num(q.x) + "," + num(q.y);
  }
  return out;
}

/// A P_ij marker at pixel q: a circle for P_12, a square for P_23, a diamond for P_31.
std::string marker_svg(pt q, int perm, const std::string& attrs) {
  const double r = 6.5;
  if (perm == 0) return "<circle cx=\"" + num(q.x) + "\" cy=\"" + num(q.y) + "\" r=\"" + num(r) + "\" " + attrs + "/>";
  if (perm == 1)
    return "<rect x=\"" + num(q.x - r) + "\" y=\"" + num(q.y - r) + "\" width=\"" + num(2 * r) + "\" height=\"" +
           num(2 * r) + "\" " + attrs + "/>";
  const double d = r * 1.35;
  return "<polygon points=\"" + num(q.x) + "," + num(q.y - d) + " " + num(q.x + d) + "," + num(q.y) + " " + num(q.x) +
         "," + num(q.y + d) + " " + num(q.x - d) + "," + num(q.y) + "\" " + attrs + "/>";
}

std::string marker_svg(const view& v, const marker& m) {
  const int l = static_cast<int>(m.loc);
  return marker_svg(v.px(m.p), m.perm,
                    "class=\"pij " + std::string(location_name[l]) + "\" data-perm=\"" + std::to_string(m.perm + 1) +
                        std::to_string((m.perm + 1) % 3 + 1) + "\" fill=\"" + location_colour[l] +
                        "\" stroke=\"#000\" stroke-width=\"1.2\"");
}

std::string line_svg(const view& v, pt a, pt b, const std::string& attrs) {
  const pt p = v.px(a), q = v.px(b);
  return "<line x1=\"" + num(p.x) + "\" y1=\"" + num(p.y) + "\" x2=\"" + num(q.x) + "\" y2=\"" + num(q.y) + "\" " + attrs +
         "/>";
}

std::string kind_phrase(const polygon_result& p) {
  std::string k = to_string(p.kind);
  if (p.kind == polygon_kind::segment && !p.bounded) k = "ray";
  else if (p.kind == polygon_kind::polygon && !p.bounded) k = "unbounded polygon";
  return k;
}

std::string svg_of(const scene& s, const judge_result& r, const std::array<double, 3>& alpha_deg, const std::string& name) {
  // Frame: the triangle, and whatever else lies within four diameters of it.
  pt centre = (1.0 / 3) * (s.apex[0] + s.apex[1] + s.apex[2]);
  double diameter = std::max({norm(s.apex[1] - s.apex[0]), norm(s.apex[2] - s.apex[1]), norm(s.apex[0] - s.apex[2])});
  if (!(diameter > 0) || !std::isfinite(diameter)) diameter = 1;
  std::vector<pt> framed(s.apex.begin(), s.apex.end());
  auto consider = [&](pt p) {
    if (norm(p - centre) <= 4 * diameter) framed.push_back(p);
  };
  for (const pt& p : s.concurrent) consider(p);
  for (const marker& m : s.pij) consider(m.p);
  if (s.meet) consider(*s.meet);
  double lo_x = HUGE_VAL, lo_y = HUGE_VAL, hi_x = -HUGE_VAL, hi_y = -HUGE_VAL;
  for (const pt& p : framed) {
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  view v;
  v.centre = {(lo_x + hi_x) / 2, (lo_y + hi_y) / 2};
  const double extent = std::max({hi_x - lo_x, hi_y - lo_y, 0.25 * diameter});
  v.scale = plot_size / (extent * 1.2);
  // What falls outside the square is not drawn, and counted in the legend.
  auto in_view = [&](pt p) { return std::fabs(p.x - v.centre.x) <= v.half() && std::fabs(p.y - v.centre.y) <= v.half(); };
  int off_view = 0;
  for (const pt& p : s.concurrent) off_view += !in_view(p);
  for (const marker& m : s.pij) off_view += !in_view(m.p);
  if (s.meet) off_view += !in_view(*s.meet);

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
    << "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" << width << "\" height=\"" << height << "\" fill=\"#ffffff\"/>\n";

  // Title: the verdicts.
  const polygon_result& T = r.polygons.concurrent;
  std::string headline = (name.empty() ? "" : name + ": ") + "the concurrent polygon " +
                         (r.exists() ? "exists" : "does not exist") + " (" + kind_phrase(T);
  if (T.area && std::isfinite(*T.area)) headline += ", area ≈ " + four_digits(*T.area);
  else if (T.area && *T.area > 0) headline += ", area beyond binary64";
  headline += ")";
  std::string crit = "criterion ";
  if (r.criterion.verdict) crit += "TRUE";
  else if (r.criterion.failed_step == 1) crit += "FALSE at Step 1";
  else {
    for (const auto& p : r.criterion.permutations)
      if (!p.satisfied) {
        crit += "FALSE at (" + std::to_string(p.i) + "," + std::to_string(p.j) + "," + std::to_string(p.k) + ")";
        break;
      }
  }
  const std::string second = crit + "  ·  cross-check " + (r.polygons.cross_check.agree ? "agrees" : "DISAGREES") +
                             "  ·  force closure " + (r.forces.force_closure ? "yes" : "no");
  o << "<text class=\"title\" x=\"12\" y=\"28\" font-size=\"19\" font-weight=\"bold\">" << escape(headline) << "</text>\n";
  o << "<text class=\"verdicts\" x=\"12\" y=\"52\" font-size=\"15\">" << escape(second) << "</text>\n";
  {
    const auto lines = wrap(r.polygons.cross_check.reason, 150);
    o << "<text class=\"reason\" x=\"12\" y=\"71\" font-size=\"11\" fill=\"#555\">";
    for (std::size_t t = 0; t < lines.size() && t < 3; ++t)
      o << "<tspan x=\"12\" dy=\"" << (t == 0 ? 0 : 14) << "\">" << escape(lines[t]) << (t == 2 && lines.size() > 3 ? " …" : "")
        << "</tspan>";
    o << "</text>\n";
  }

  // The plot, clipped to its square.
  o << "<defs><clipPath id=\"plot\"><rect x=\"" << plot_x << "\" y=\"" << plot_y << "\" width=\"" << plot_size
    << "\" height=\"" << plot_size << "\"/></clipPath>"
    << "<marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
       "orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#000\"/></marker></defs>\n";
  o << "<rect class=\"frame\" x=\"" << plot_x << "\" y=\"" << plot_y << "\" width=\"" << plot_size << "\" height=\""
    << plot_size << "\" fill=\"#fbfbfb\" stroke=\"#999\"/>\n";
  o << "<g clip-path=\"url(#plot)\">\n";
  const std::vector<pt> box = v.box(1.5);
  const double reach = 4 * v.half() + norm(centre - v.centre) + 4 * diameter;
  for (int i = 0; i < 3; ++i) {
    if (s.dir[i]) {
      const auto& d = *s.dir[i];
      std::vector<pt> sector = clip(clip(box, s.apex[i], d[0]), s.apex[i], -1.0 * d[1]);
      if (sector.size() >= 3)
        o << "<polygon class=\"sector\" data-contact=\"" << i + 1 << "\" points=\"" << points_attr(v, sector)
          << "\" fill=\"" << sector_colour[i] << "\" fill-opacity=\"0.12\" stroke=\"none\"/>\n";
      for (int sd = 0; sd < 2; ++sd)
        o << line_svg(v, s.apex[i], s.apex[i] + reach * d[sd],
                      "class=\"ray\" data-contact=\"" + std::to_string(i + 1) + "\" data-side=\"" + (sd ? "+" : "-") +
                          "\" stroke=\"" + sector_colour[i] + "\" stroke-width=\"1.6\"")
          << "\n";
    } else if (s.tangent[i]) {
      o << line_svg(v, s.apex[i], s.apex[i] + reach * *s.tangent[i],
                    "class=\"ray tangent\" data-contact=\"" + std::to_string(i + 1) + "\" stroke=\"" + sector_colour[i] +
                        "\" stroke-width=\"1.6\" stroke-dasharray=\"7,4\"")
        << "\n";
    }
  }
  // T, by its kind.
  if (T.kind == polygon_kind::polygon) {
    std::vector<pt> region = s.concurrent;
    if (!T.bounded) {  // the view's part of it: the box cut by the six boundary lines
      region = box;
      for (int i = 0; i < 3; ++i) region = clip(clip(region, s.apex[i], (*s.dir[i])[0]), s.apex[i], -1.0 * (*s.dir[i])[1]);
    }
    o << "<polygon class=\"concurrent\" points=\"" << points_attr(v, region) << "\" fill=\"" << polygon_fill
      << "\" fill-opacity=\"0.8\" stroke=\"#880e4f\" stroke-width=\"2\"/>\n";
  } else if (T.kind == polygon_kind::segment && !s.concurrent.empty()) {
    const pt a = s.concurrent.front();
    const pt b = s.ray ? a + reach * *s.ray : s.concurrent.back();
    o << line_svg(v, a, b, std::string("class=\"concurrent\" stroke=\"") + polygon_fill + "\" stroke-width=\"6\" stroke-linecap=\"round\"")
      << "\n";
  } else if (T.kind == polygon_kind::point && !s.concurrent.empty()) {
    const pt q = v.px(s.concurrent.front());
    o << "<circle class=\"concurrent\" cx=\"" << num(q.x) << "\" cy=\"" << num(q.y) << "\" r=\"13\" fill=\"" << polygon_fill
      << "\"/>\n";
  }
  for (const pt& p : s.concurrent) {
    if (!in_view(p)) continue;
    const pt q = v.px(p);
    o << "<circle class=\"vertex\" cx=\"" << num(q.x) << "\" cy=\"" << num(q.y) << "\" r=\"3\" fill=\"#880e4f\"/>\n";
  }
  // The contact triangle, then T ∩ triangle.
  o << "<polygon class=\"triangle\" points=\"" << points_attr(v, {s.apex[0], s.apex[1], s.apex[2]})
    << "\" fill=\"none\" stroke=\"#000\" stroke-width=\"2.2\"/>\n";
  const polygon_result& E = r.polygons.equilibrium;
  if (E.kind != polygon_kind::empty && !s.equilibrium.empty()) {
    const std::string attrs = "class=\"equilibrium\" fill=\"none\" stroke=\"#000\" stroke-width=\"2.5\" stroke-dasharray=\"5,3\"";
    if (E.kind == polygon_kind::polygon) {
      o << "<polygon points=\"" << points_attr(v, s.equilibrium) << "\" " << attrs << "/>\n";
    } else if (E.kind == polygon_kind::point) {
      const pt q = v.px(s.equilibrium.front());
      o << "<circle cx=\"" << num(q.x) << "\" cy=\"" << num(q.y) << "\" r=\"10\" " << attrs << "/>\n";
    } else
      o << line_svg(v, s.equilibrium.front(), s.equilibrium.back(), attrs + " stroke-linecap=\"round\"") << "\n";
  }
  // Witness forces: lines of action, then arrows at the contacts (when
  // printed: forces null draws none).
  if (r.forces.witness && r.forces.witness->forces_inside) {
    for (int i = 0; i < 3; ++i) {
      const pt d = unit(s.force[i]);
      o << line_svg(v, s.apex[i] - reach * d, s.apex[i] + reach * d,
                    "class=\"action\" data-contact=\"" + std::to_string(i + 1) +
                        "\" stroke=\"#2e7d32\" stroke-width=\"1\" stroke-dasharray=\"2,3\"")
        << "\n";
    }
    for (int i = 0; i < 3; ++i) {
      const pt tip = s.apex[i] + (0.3 * diameter) * s.force[i];  // the largest force is 0.3 diameters long
      o << line_svg(v, s.apex[i], tip,
                    "class=\"force\" data-contact=\"" + std::to_string(i + 1) +
                        "\" stroke=\"#000\" stroke-width=\"2.4\" marker-end=\"url(#arrow)\"")
        << "\n";
    }
    if (s.meet && in_view(*s.meet)) {
      const pt q = v.px(*s.meet);
      o << "<circle class=\"meet\" cx=\"" << num(q.x) << "\" cy=\"" << num(q.y)
        << "\" r=\"5\" fill=\"#fff\" stroke=\"#2e7d32\" stroke-width=\"2\"/>\n";
    }
  }
  for (const marker& m : s.pij)
    if (in_view(m.p)) o << marker_svg(v, m) << "\n";
  for (int i = 0; i < 3; ++i) {
    const pt q = v.px(s.apex[i]);
    const pt away = unit(s.apex[i] - centre);
    o << "<circle class=\"apex\" data-contact=\"" << i + 1 << "\" cx=\"" << num(q.x) << "\" cy=\"" << num(q.y)
      << "\" r=\"4.5\" fill=\"" << sector_colour[i] << "\" stroke=\"#000\"/>\n";
    o << "<text class=\"apex-label\" x=\"" << num(q.x + 16 * away.x - 8) << "\" y=\"" << num(q.y - 16 * away.y + 5)
      << "\" font-size=\"15\" font-weight=\"bold\" fill=\"" << sector_colour[i] << "\">C" << i + 1 << "</text>\n";
  }
  o << "</g>\n";

  // Legend.
  o << "<g class=\"legend\" font-size=\"13\">\n";
  int y = plot_y + 14;
  auto text = [&](int x, const std::string& t, const std::string& extra = "") {
    o << "<text x=\"" << x << "\" y=\"" << y + 4 << "\"" << extra << ">" << escape(t) << "</text>\n";
  };
  auto heading = [&](const std::string& t) {
    y += 8;
    text(legend_x, t, " font-weight=\"bold\"");
    y += 20;
  };
  heading("Frictional sectors");
  y -= 4;
  text(legend_x, "ψ half-angle, α friction angle, δ normal off the plane", " fill=\"#555\" font-size=\"11\"");
  y += 18;
  for (int i = 0; i < 3; ++i) {
    const sector_info& si = r.sectors[i];
    o << "<rect x=\"" << legend_x << "\" y=\"" << y - 6 << "\" width=\"22\" height=\"12\" fill=\"" << sector_colour[i]
      << "\" fill-opacity=\"" << (si.exists ? "0.3" : "0") << "\" stroke=\"" << sector_colour[i] << "\""
      << (si.tangent ? " stroke-dasharray=\"4,2\"" : "") << "/>\n";
    const std::string a = "α = " + four_digits(alpha_deg[i]) + "°", d = "δ = " + four_digits(si.delta_deg) + "°";
    std::string t = "S" + std::to_string(i + 1);
    if (si.pyramid_edges > 0) {  // a pyramid: its wedge, beside the circular cone's sector at its mu
      const std::string m = std::to_string(si.pyramid_edges) + "-edge pyramid";
      const std::string cone = si.cone_half_angle_deg ? "cone ψ = " + four_digits(*si.cone_half_angle_deg) + "°" : "no cone sector";
      if (si.exists) t += ": ψ = " + four_digits(*si.half_angle_deg) + "°  (" + m + "; " + cone + ")";
      else if (si.tangent) t += " tangent: the plane touches the " + m;
      else t += " absent: the plane misses the " + m;
    } else if (si.exists) {
      t += ": ψ = " + four_digits(*si.half_angle_deg) + "°  (" + a + ", " + d + ")";
    } else if (si.tangent) {
      t += " tangent: " + d + " = α, one ray";
    } else {
      t += " absent: " + d + " > " + a;
    }
    text(legend_x + 30, t);
    y += 20;
  }
  heading("Polygons");
  o << "<rect x=\"" << legend_x << "\" y=\"" << y - 6 << "\" width=\"22\" height=\"12\" fill=\"" << polygon_fill
    << "\" fill-opacity=\"0.8\"/>\n";
  text(legend_x + 30, "T = S1 ∩ S2 ∩ S3: " + kind_phrase(T));
  y += 20;
  o << "<line x1=\"" << legend_x << "\" y1=\"" << y << "\" x2=\"" << legend_x + 22 << "\" y2=\"" << y
    << "\" stroke=\"#000\" stroke-width=\"2.5\" stroke-dasharray=\"5,3\"/>\n";
  text(legend_x + 30, "T ∩ triangle: " + kind_phrase(E));
  y += 20;
  o << "<line x1=\"" << legend_x << "\" y1=\"" << y << "\" x2=\"" << legend_x + 22 << "\" y2=\"" << y
    << "\" stroke=\"#000\" stroke-width=\"2.2\"/>\n";
  text(legend_x + 30, "contact triangle C1 C2 C3");
  y += 20;
  heading("Criterion: points of P_ij against S_k");
  for (int l = 0; l < 3; ++l) {
    o << "<rect x=\"" << legend_x << "\" y=\"" << y - 6 << "\" width=\"12\" height=\"12\" fill=\"" << location_colour[l]
      << "\" stroke=\"#000\"/>\n";
    text(legend_x + 30, location_name[l]);
    y += 19;
  }
  if (r.criterion.permutations.empty()) {
    text(legend_x, "not evaluated: a sector is missing (Step 1)");
    y += 20;
  }
  for (const auto& p : r.criterion.permutations) {
    o << marker_svg(pt{static_cast<double>(legend_x + 6), static_cast<double>(y)}, p.i - 1,
                    "class=\"legend-marker\" fill=\"#fff\" stroke=\"#000\" stroke-width=\"1.2\"")
      << "\n";
    text(legend_x + 30, "P" + std::to_string(p.i) + std::to_string(p.j) + " vs S" + std::to_string(p.k) + ": " +
                            std::to_string(p.inside) + " in, " + std::to_string(p.boundary) + " on, " +
                            std::to_string(p.outside) + " out: " + (p.satisfied ? "satisfied" : "NOT satisfied"));
    y += 21;
  }
  heading("Internal forces");
  if (r.forces.witness && !r.forces.witness->forces_inside) {
    text(legend_x, "force closure: no witness in doubles (not drawn)");
    y += 20;
  } else if (r.forces.witness) {
    o << "<line x1=\"" << legend_x << "\" y1=\"" << y << "\" x2=\"" << legend_x + 22 << "\" y2=\"" << y
      << "\" stroke=\"#000\" stroke-width=\"2.4\" marker-end=\"url(#arrow)\"/>\n";
    text(legend_x + 30, "witness forces (force closure)");
    y += 20;
    o << "<line x1=\"" << legend_x << "\" y1=\"" << y << "\" x2=\"" << legend_x + 22 << "\" y2=\"" << y
      << "\" stroke=\"#2e7d32\" stroke-dasharray=\"2,3\"/>\n";
    const auto& w = *r.forces.witness;
    text(legend_x + 30, w.meet == lines_meet::parallel
                            ? "lines of action: parallel"
                            : std::string("lines of action meet ") + (*w.point_in_triangle ? "inside" : "outside") +
                                  " the triangle");
    y += 20;
  } else {
    text(legend_x, "not force-closure: no witness");
    y += 20;
  }
  if (off_view > 0) {
    y += 6;
    text(legend_x, std::to_string(off_view) + " point" + (off_view > 1 ? "s" : "") + " beyond the view, not drawn",
         " fill=\"#555\"");
    y += 20;
  }
  y += 6;
  text(legend_x, "Verdicts and locations exact;", " fill=\"#555\" font-size=\"11\"");
  y += 15;
  text(legend_x, "coordinates double approximations.", " fill=\"#555\" font-size=\"11\"");
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace

picture draw(const grasp& g, const draw_options& options) {
  picture out;
  const detail::judgment j(g, options.settings);  // judged once: the picture shows the judgment's own regions
  std::array<double, 3> alpha_deg;
  for (int i = 0; i < 3; ++i)  // for the legend only
    alpha_deg[i] = std::atan(g.friction_coefficient(i).get_d()) * (180 / 3.14159265358979323846);
  out.svg = svg_of(build_scene(j), j.result, alpha_deg, options.name);
  out.judgment = j.result;
  return out;
}

}  // namespace concur
