// The concurrent polygon's area from its exact vertices: double intervals
// first, MPFR intervals on the exact frame when they cannot certify it
// (docs/math.md 6).
#include "area.hpp"

#include <mpfr.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "exact/dw_ball.hpp"
#include "exact/ladder.hpp"
#include "exact/rounding.hpp"
#include "exact/mp_interval.hpp"

namespace concur::detail {
namespace {

/// A faithful rounding of a real known to lie in [lo, hi] (any rounding
/// mode): a double c with the real strictly between c's neighbours, so that
/// c is one of the two doubles around it; exact when lo == hi.  Nothing when
/// the interval is wider, or c is beyond [2^-1021, DBL_MAX / 2] (the next
/// stages give those a decimal).
std::optional<double> faithful_in(double lo, double hi) {
  if (lo == 0 && hi == 0) return 0.0;
  const double c = lo == hi ? lo : 0.5 * lo + 0.5 * hi;
  if (!(std::fabs(c) >= 0x1p-1021 && std::fabs(c) <= DBL_MAX / 2)) return std::nullopt;  // also NaN
  if (lo == hi) return c;
  // The neighbours are c -+ g or closer, g the nearer one's distance.
  const double g = dw_ball_detail::gap_to_neighbours(c);  // exact
  // Rounding is monotone and g a double, so a rounded c - lo below g shows
  // c - lo < g, in any mode: then lo > c - g and hi < c + g.
  if (lo <= c && c <= hi && c - lo < g && hi - c < g) return c;
  return std::nullopt;
}

/// The integer setup's map (planar.cpp), recomputed from the grasp for the
/// multi-precision stage: positions R_i = L r_i (L the lcm of their
/// denominators), u = R_2 - R_1, K = u x (R_3 - R_2), v = K x u.  The frame
/// maps object areas to frame areas by L^2 |u|^2 2^iso |K|, and a frame point
/// (x, y) to r_1 + x u / (|u|^2 L 2^iso) + y v / (|v|^2 L).
struct integer_map : integer_axes {
  long iso = 0;
};

integer_map integer_map_of(const prepared& pr) {
  integer_map m;
  static_cast<integer_axes&>(m) = pr.data().axes();  // GMP integers, kept by the integer setup
  m.iso = pr.data().iso();
  return m;
}

/// Stage 1: the vertices of the interval frame (the exact frame times powers
/// of two), the shoelace and the scale in double intervals.  A faithful
/// rounding of the area when the order's turns are all proved left and the
/// interval shows one (faithful_in).  `turns_proved` tells whether the
/// turns were.
std::optional<double> by_doubles(const prepared& pr, const std::vector<std::size_t>& order, const interval_points& at,
                                 bool& turns_proved) {
  turns_proved = false;
  const plane_embedding::interval_power& x = pr.embedding().area_divisor();
  CGAL::Protect_FPU_rounding<true> guard;
  std::vector<vec2<interval>> p;
  p.reserve(order.size());
  for (std::size_t i : order) {
    if (!at[i]) return std::nullopt;
    p.push_back(*at[i]);
  }
  const std::size_t n = p.size();
  if (n < 3) return std::nullopt;
  for (std::size_t k = 0; k < n; ++k) {
    const interval turn = cross(p[(k + 1) % n] - p[k], p[(k + 2) % n] - p[(k + 1) % n]);
    if (!(turn.inf() > 0)) return std::nullopt;
  }
  turns_proved = true;
  interval twice(0);
  for (std::size_t k = 1; k + 1 < n; ++k) twice += cross(p[k] - p[0], p[k + 1] - p[0]);
  if (!(twice.inf() > 0)) return std::nullopt;
  if (!(x.lo > 0)) return std::nullopt;
  const interval a = twice / interval(x.lo, x.hi) * interval(0.5);
  const long e = 2 * pr.apex_exponent() - x.exponent;
  if (e > 4000 || e < -4000) return std::nullopt;
  const double lo = std::ldexp(a.inf(), static_cast<int>(e)), hi = std::ldexp(a.sup(), static_cast<int>(e));
  if (!(lo >= DBL_MIN && hi <= DBL_MAX)) return std::nullopt;  // out of the normal range (also NaN): ldexp inexact
  return faithful_in(lo, hi);
}

/// Stage 2 (docs/math.md 8b): the vertices' points, the shoelace and the
/// scale in double-word balls (dw_frame.hpp), from the exact data; a
/// faithful rounding when the turns are proved left (here, or already:
/// `turns_proved`) and the ball shows one.
CONCUR_DW_HOT std::optional<double> by_double_words(const prepared& pr, const region& r,
                                                    const std::vector<std::size_t>& order, bool turns_proved) {
  const dw_setup* s = pr.dw();
  if (!s) return std::nullopt;
  const nearest_rounding nearest;
  const std::size_t n = order.size();
  if (n < 3) return std::nullopt;
  // The points stay in dw_point's cache (a polygon of at most nine lines
  // has at most nine vertices): pointers to them, without an allocation.
  constexpr std::size_t most = 9;
  if (n > most) return std::nullopt;  // (not reached: T ∩ triangle has nine lines)
  std::array<const vec2<dw_ball>*, most> p;
  for (std::size_t k = 0; k < n; ++k) p[k] = &pr.dw_point(r.vertices[order[k]]);
  bool known = false;
  for (std::size_t k = 0; k < n && !turns_proved; ++k) {
    const dw_ball turn = cross(*p[(k + 1) % n] - *p[k], *p[(k + 2) % n] - *p[(k + 1) % n]);
    if (dw_sign(turn, known) <= 0 || !known) return std::nullopt;
  }
  dw_ball twice;
  for (std::size_t k = 1; k + 1 < n; ++k) twice = twice + cross(*p[k] - *p[0], *p[k + 1] - *p[0]);
  return faithful_double(twice * s->area_scale);
}

mp_interval enclose_mp(const element& x, const std::array<std::optional<mp_interval>, 3>& roots, long prec) {
  mp_interval sum = mp_interval::of(mpz_class(0), prec);
  for (int m = 0; m < 8; ++m) {
    if (!(x.used & (1u << m))) continue;
    mp_interval term = mp_interval::of(static_cast<mpq_class>(x.c[m]).get_num(), prec);
    for (int k = 0; k < 3; ++k)
      if (m & (1 << k)) term = term * *roots[k];
    sum = sum + term;
  }
  return sum;
}

struct mp_point {
  mp_interval x, y;
};

mp_interval cross_mp(const mp_point& o, const mp_point& a, const mp_point& b) {  // cross(a - o, b - o)
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Whether hi - lo < 2^-bits lo (lo > 0).
bool narrow(const mp_interval& v, long bits) {
  mpfr_t w;
  mpfr_init2(w, 64);
  mpfr_sub(w, v.hi(), v.lo(), MPFR_RNDU);
  mpfr_div(w, w, v.lo(), MPFR_RNDU);
  const bool ok = mpfr_cmp_si_2exp(w, 1, -bits) < 0;
  mpfr_clear(w);
  return ok;
}

}  // namespace

interval_points points_of(const prepared& pr, const region& r) {
  interval_points out(r.vertices.size());
  CGAL::Protect_FPU_rounding<true> guard;
  for (std::size_t k = 0; k < r.vertices.size(); ++k) {
    const homogeneous_point<interval> h = point_of(pr.interval_frame(), r.vertices[k]);
    if (h.w.inf() > 0 || h.w.sup() < 0) out[k] = vec2<interval>{h.x / h.w, h.y / h.w};
  }
  return out;
}

namespace {

/// Stage 2 from the vertices' points p of a frame that is the exact one times
/// 2^-shift (the interval frame's scale: shift = apex_exponent(); the exact
/// frame: 0), enclosed at `prec` bits: the area if they settle it, the order
/// corrected as area_of says.
std::optional<certified_area> area_from(const std::vector<mp_point>& p, std::vector<std::size_t>& order,
                                        const integer_map& sc, long prec, long shift) {
  const std::size_t n = order.size();
  auto left_turns = [&](int& undecided) {
    bool all = true;
    for (std::size_t k = 0; k < n; ++k) {
      const int s = cross_mp(p[order[k]], p[order[(k + 1) % n]], p[order[(k + 2) % n]]).sign();
      if (s == 0) ++undecided;
      all = all && s > 0;
    }
    return all;
  };
  int undecided = 0;
  if (!left_turns(undecided)) {
    if (undecided > 0) return std::nullopt;
    // A wrong order (vertices closer than their approximations' error):
    // sort about the first vertex by proved turns (a convex polygon).
    bool sorted = true;
    for (std::size_t a = 2; a < n && sorted; ++a)
      for (std::size_t b = a; b > 1 && sorted; --b) {
        const int s = cross_mp(p[order[0]], p[order[b - 1]], p[order[b]]).sign();
        if (s == 0) sorted = false;
        if (s < 0) std::swap(order[b - 1], order[b]);
        else break;
      }
    undecided = 0;
    if (!sorted || !left_turns(undecided)) return std::nullopt;
  }
  mp_interval twice = mp_interval::of(mpz_class(0), prec);
  for (std::size_t k = 1; k + 1 < n; ++k) twice = twice + cross_mp(p[order[0]], p[order[k]], p[order[k + 1]]);
  const mp_interval denominator = mp_interval::of(sc.l * sc.l * sc.uu, prec) * mp_interval::of(sc.kk, prec).sqrt();
  const mp_interval a = (twice / denominator).times_power_of_two(2 * shift - 1 - sc.iso);
  if (a.sign() <= 0) return std::nullopt;
  const bool normal = mpfr_cmp_d(a.lo(), DBL_MIN) >= 0 && mpfr_cmp_d(a.hi(), DBL_MAX) <= 0;
  if (normal) {
    const double lo = mpfr_get_d(a.lo(), MPFR_RNDN), hi = mpfr_get_d(a.hi(), MPFR_RNDN);
    if (lo == hi) return certified_area{lo, "", true};  // correctly rounded
    if (narrow(a, 80)) return certified_area{0.5 * lo + 0.5 * hi, "", true};  // a hair from a rounding tie
    return std::nullopt;
  }
  if (!narrow(a, 64)) return std::nullopt;
  certified_area out;
  out.value = mpfr_get_d(a.lo(), MPFR_RNDN);
  out.decimal = decimal_of(a.lo());
  out.certified = true;
  return out;
}

/// The points P / W of the n vertices, point(k) giving vertex k's in MPFR
/// intervals, or nothing where a W holds 0.
template <class Point>
std::optional<std::vector<mp_point>> mp_points(std::size_t n, Point&& point) {
  std::vector<mp_point> p;
  p.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const homogeneous_point<mp_interval> h = point(k);
    if (h.w.contains_zero()) return std::nullopt;
    p.push_back({h.x / h.w, h.y / h.w});
  }
  return p;
}

}  // namespace

certified_area area_of(const prepared& pr, const region& r, std::vector<std::size_t>& order, const interval_points& at) {
  bool turns_proved = false;
  if (const auto v = by_doubles(pr, order, at, turns_proved)) return {*v, "", true};
  if (const auto v = by_double_words(pr, r, order, turns_proved)) return {*v, "", true};
  const integer_map sc = integer_map_of(pr);
  // Stage 2a: the interval frame's scale at the ladder's precision, built
  // once per grasp and shared with the signs (when the ladder pays).
  if (pr.signs().ladder_pays()) {
    std::vector<mp_point> p;  // the vertices' points, shared with their approximations (prepared::mp_point)
    p.reserve(r.vertices.size());
    for (const vertex& v : r.vertices) {
      const vec2<mp_interval>* q = pr.mp_point(v);
      if (!q) break;
      p.push_back({q->x, q->y});
    }
    if (p.size() == r.vertices.size())
      if (const auto a = area_from(p, order, sc, ladder_precision, pr.apex_exponent())) return *a;
  }
  // Stage 2b: the exact frame's points, enclosed at rising precision.
  const frame<element>& f = pr.exact_frame();
  const radicands* rad = f.apex[0].x.r;
  std::vector<homogeneous_point<element>> exact;
  exact.reserve(r.vertices.size());
  for (const vertex& v : r.vertices) exact.push_back(point_of(f, v));
  for (long prec = 128; prec <= 16384; prec *= 2) {
    std::array<std::optional<mp_interval>, 3> roots;
    for (int k = 0; k < 3; ++k)
      roots[k] = mp_interval::of(static_cast<mpq_class>(rad->product[1 << k]).get_num(), prec).sqrt();
    const auto p = mp_points(exact.size(), [&](std::size_t k) {
      const homogeneous_point<element>& h = exact[k];
      return homogeneous_point<mp_interval>{enclose_mp(h.x, roots, prec), enclose_mp(h.y, roots, prec),
                                            enclose_mp(h.w, roots, prec)};
    });
    if (!p) continue;
    if (const auto a = area_from(*p, order, sc, prec, 0)) return *a;
  }
  return {};
}

namespace {

/// Stage 1 for vertices: the map's enclosures scaled once per grasp, then
/// each vertex in double intervals (the caller sets upward rounding).
struct interval_map {
  std::array<interval, 3> origin, u, v;
  bool ok = true;
};

/// 2^e for |e| <= 1022, built from its bits.
double power_of_two(long e) {
  const std::uint64_t bits = static_cast<std::uint64_t>(e + 1023) << 52;
  double out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}

interval_map map_of(const prepared& pr) {
  const plane_embedding& emb = pr.embedding();
  const long a = pr.apex_exponent();
  interval_map m;
  // t 2^e, exactly (ldexp is exact away from overflow and underflow).
  auto scaled = [&](double lo, double hi, long e) {
    if (lo == 0 && hi == 0) return interval(0);
    if (e > 2000 || e < -2000) {
      m.ok = false;
      return interval(0);
    }
    // Two exact power-of-two factors (each within the normal range): no libm call.
    const long e1 = e / 2, e2 = e - e / 2;
    const double l = lo * power_of_two(e1) * power_of_two(e2), h = hi * power_of_two(e1) * power_of_two(e2);
    auto fine = [](double z, double from) { return (z == 0 && from == 0) || (std::isfinite(z) && std::fabs(z) >= 0x1p-1000); };
    if (!fine(l, lo) || !fine(h, hi)) m.ok = false;
    return m.ok ? interval(l, h) : interval(0);
  };
  for (int d = 0; d < 3; ++d) {
    const auto& U = emb.u_enclosure()[d];
    const auto& V = emb.v_enclosure()[d];
    const auto& O = emb.origin_enclosure()[d];
    if (!std::isfinite(O[0]) || !std::isfinite(O[1])) m.ok = false;
    m.origin[d] = m.ok ? interval(O[0], O[1]) : interval(0);
    m.u[d] = scaled(U.lo, U.hi, a + U.exponent);
    m.v[d] = scaled(V.lo, V.hi, a + V.exponent);
  }
  return m;
}

std::optional<std::array<double, 3>> vertex_by_doubles(const interval_map& m, const std::optional<vec2<interval>>& at) {
  if (!at) return std::nullopt;
  const interval &x = at->x, &y = at->y;
  std::array<double, 3> out;
  for (int d = 0; d < 3; ++d) {
    const interval c = m.origin[d] + x * m.u[d] + y * m.v[d];
    const std::optional<double> rounded = faithful_in(c.inf(), c.sup());  // nothing for an infinite or NaN end
    if (!rounded) return std::nullopt;
    out[d] = *rounded;
  }
  return out;
}

/// Stage 2 for one point (x, y) of the balls' frame: each coordinate
/// faithfully rounded, or nothing.
CONCUR_DW_HOT std::optional<std::array<double, 3>> point_by_double_words(const dw_setup& s, const vec2<dw_ball>& p) {
  const nearest_rounding nearest;
  std::array<double, 3> out;
  for (int d = 0; d < 3; ++d) {
    const std::optional<double> c = faithful_double(s.origin[d] + p.x * s.u[d] + p.y * s.v[d]);
    if (!c) return std::nullopt;
    out[d] = *c;
  }
  return out;
}

/// Stage 2 for one point P / W of the exact frame (nothing if 16,384 bits do not settle it).
std::optional<certified_xyz> frame_point_by_mpfr(const prepared& pr, const integer_map& m,
                                                 const homogeneous_point<element>& h);
std::optional<certified_xyz> ladder_point_by_mpfr(const prepared& pr, const integer_map& m,
                                                  const vec2<mp_interval>& q);

certified_xyz vertex_by_mpfr(const prepared& pr, const integer_map& m, const vertex& v) {
  if (pr.signs().ladder_pays())
    if (const vec2<mp_interval>* q = pr.mp_point(v))
      if (const auto p = ladder_point_by_mpfr(pr, m, *q)) return *p;
  if (const auto p = frame_point_by_mpfr(pr, m, point_of(pr.exact_frame(), v))) return *p;
  certified_xyz out;  // never seen
  out.value = pr.embedding().approx_3d(v.approx[0], v.approx[1], static_cast<int>(pr.apex_exponent()));
  return out;
}

}  // namespace

std::vector<certified_xyz> vertices_of(const prepared& pr, const region& r, const std::vector<std::size_t>& which,
                                       const interval_points& at) {
  std::vector<certified_xyz> out(which.size());
  std::vector<bool> done(which.size(), false);
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const interval_map m = map_of(pr);
    if (m.ok)
      for (std::size_t k = 0; k < which.size(); ++k)
        if (const auto p = vertex_by_doubles(m, at[which[k]])) {
          out[k].value = *p;
          done[k] = true;
        }
  }
  std::optional<integer_map> m;  // once, for the vertices the doubles leave
  for (std::size_t k = 0; k < which.size(); ++k)
    if (!done[k])
      if (const dw_setup* s = pr.dw())
        if (const auto p = point_by_double_words(*s, pr.dw_point(r.vertices[which[k]]))) {
          out[k].value = *p;
          done[k] = true;
        }
  for (std::size_t k = 0; k < which.size(); ++k)
    if (!done[k]) {
      if (!m) m = integer_map_of(pr);
      out[k] = vertex_by_mpfr(pr, *m, r.vertices[which[k]]);
    }
  return out;
}

namespace {

/// An MPFR number holding a double exactly.
struct mpfr_double {
  mpfr_t x;
  explicit mpfr_double(double d) {
    mpfr_init2(x, 53);
    mpfr_set_d(x, d, MPFR_RNDN);
  }
  ~mpfr_double() { mpfr_clear(x); }
  mpfr_double(const mpfr_double&) = delete;
  mpfr_double& operator=(const mpfr_double&) = delete;
  mpfr_srcptr get() const { return x; }
};

/// The object-frame point r_1 + x u / (|u|^2 L 2^iso) + y v / (|v|^2 L) of
/// the exact-frame point (x, y) enclosed at `prec` bits, if each coordinate's
/// enclosure is within 2^-80 of the coordinate relatively (so the one
/// rounding of its midpoint is faithful), or is exactly {0}, or holds 0 and
/// `is_zero(d)` proves coordinate d exactly 0 (null: nothing proves it).
std::optional<certified_xyz> object_point(const prepared& pr, const integer_map& m, const mp_interval& x,
                                          const mp_interval& y, long prec,
                                          const std::function<bool(int)>& is_zero = nullptr) {
  const mpfr_double dbl_max(DBL_MAX), dbl_min(DBL_MIN);
  const grasp& g = pr.source();
  const std::array<mpz_class, 3>&u = m.u, &w = m.v;
  const mpz_class u_den = (m.uu * m.l) << static_cast<mp_bitcnt_t>(m.iso), w_den = m.vv * m.l;
  const mp_interval ud = mp_interval::of(u_den, prec), wd = mp_interval::of(w_den, prec);
  std::array<std::optional<mp_interval>, 3> c;
  std::array<bool, 3> zero{};
  mpfr_t width, least;
  mpfr_inits2(64, width, least, (mpfr_ptr) nullptr);
  bool ok = true;
  for (int d = 0; d < 3 && ok; ++d) {
    const mp_interval o = mp_interval::between(g[0].position[d], g[0].position[d], prec);
    c[d] = o + x * mp_interval::of(u[d], prec) / ud + y * mp_interval::of(w[d], prec) / wd;
    if (c[d]->contains_zero()) {
      zero[d] = (mpfr_zero_p(c[d]->lo()) && mpfr_zero_p(c[d]->hi())) || (is_zero && is_zero(d));
      ok = zero[d];
      continue;
    }
    mpfr_sub(width, c[d]->hi(), c[d]->lo(), MPFR_RNDU);
    mpfr_mul_2si(width, width, 80, MPFR_RNDU);
    mpfr_abs(least, mpfr_sgn(c[d]->lo()) > 0 ? c[d]->lo() : c[d]->hi(), MPFR_RNDD);  // the end nearer 0
    ok = mpfr_lessequal_p(width, least);
  }
  certified_xyz out;
  if (ok)
    for (int d = 0; d < 3; ++d) {
      if (zero[d]) {
        out.value[d] = 0;
        continue;
      }
      mpfr_t mid;
      mpfr_init2(mid, prec + 1);
      mpfr_add(mid, c[d]->lo(), c[d]->hi(), MPFR_RNDN);  // exact at prec + 1 bits
      mpfr_div_2ui(mid, mid, 1, MPFR_RNDN);
      out.value[d] = mpfr_get_d(mid, MPFR_RNDN);
      const bool beyond = mpfr_cmpabs(mid, dbl_max.get()) > 0 || mpfr_cmpabs(mid, dbl_min.get()) < 0;
      if (beyond) out.decimal[d] = decimal_of(mid);
      mpfr_clear(mid);
    }
  mpfr_clears(width, least, (mpfr_ptr) nullptr);
  if (ok) return out;
  return std::nullopt;
}

/// Whether coordinate d of the exact-frame point P / W is exactly 0: with
/// r_1's coordinate p / q, the element q (P_x u_d wd + P_y v_d ud) + p W ud wd
/// (ud = |u|^2 L 2^iso, wd = |v|^2 L) is that coordinate times q W ud wd.
bool exactly_zero(const prepared& pr, const integer_map& m, const homogeneous_point<element>& h, int d) {
  const radicands* rad = h.w.r;
  const mpq_class& o = pr.source()[0].position[static_cast<std::size_t>(d)];
  const mpz_class ud = (m.uu * m.l) << static_cast<mp_bitcnt_t>(m.iso), wd = m.vv * m.l;
  auto constant = [&](const mpz_class& z) { return element(rad, to_exact(z)); };
  const element sum = constant(o.get_den()) * (h.x * constant(m.u[d] * wd) + h.y * constant(m.v[d] * ud)) +
                      constant(o.get_num() * ud * wd) * h.w;
  return sign(sum) == 0;
}

/// Stage 2a for a point given in the ladder's frame (the interval frame's
/// scale, ladder_precision bits).
std::optional<certified_xyz> ladder_point_by_mpfr(const prepared& pr, const integer_map& m,
                                                  const vec2<mp_interval>& q) {
  const long a = pr.apex_exponent();  // exact = interval frame point times 2^a
  return object_point(pr, m, q.x.times_power_of_two(a), q.y.times_power_of_two(a), ladder_precision);
}

std::optional<certified_xyz> frame_point_by_mpfr(const prepared& pr, const integer_map& m,
                                                 const homogeneous_point<element>& h) {
  const radicands* rad = pr.exact_frame().apex[0].x.r;
  std::array<std::optional<bool>, 3> zero;  // exactly_zero's answers, once each
  auto is_zero = [&](int d) {
    std::optional<bool>& z = zero[static_cast<std::size_t>(d)];
    if (!z) z = exactly_zero(pr, m, h, d);
    return *z;
  };
  for (long prec = 128; prec <= 16384; prec *= 2) {
    std::array<std::optional<mp_interval>, 3> roots;
    for (int j = 0; j < 3; ++j)
      roots[j] = mp_interval::of(static_cast<mpq_class>(rad->product[1 << j]).get_num(), prec).sqrt();
    const mp_interval hw = enclose_mp(h.w, roots, prec);
    if (hw.contains_zero()) continue;
    if (auto p = object_point(pr, m, enclose_mp(h.x, roots, prec) / hw, enclose_mp(h.y, roots, prec) / hw, prec, is_zero))
      return p;
  }
  return std::nullopt;
}

}  // namespace

std::optional<certified_xyz> certified_point(const prepared& pr, const homogeneous_point<interval>& quick,
                                            const std::function<homogeneous_point<dw_ball>(const dw_setup&)>& balls,
                                            const std::function<homogeneous_point<element>()>& exact) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const interval_map m = map_of(pr);
    if (m.ok && (quick.w.inf() > 0 || quick.w.sup() < 0))
      if (const auto p = vertex_by_doubles(m, vec2<interval>{quick.x / quick.w, quick.y / quick.w})) {
        certified_xyz out;
        out.value = *p;
        return out;
      }
  }
  if (const dw_setup* s = pr.dw())
    if (const auto p = point_by_double_words(*s, [&] {
          const nearest_rounding nearest;
          const homogeneous_point<dw_ball> h = balls(*s);
          return vec2<dw_ball>{h.x / h.w, h.y / h.w};
        }())) {
      certified_xyz out;
      out.value = *p;
      return out;
    }
  return frame_point_by_mpfr(pr, integer_map_of(pr), exact());
}

}  // namespace concur::detail
