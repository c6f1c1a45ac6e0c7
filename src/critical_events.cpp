// The events of the critical friction coefficient (critical_events.hpp).
#include "critical_events.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "exact/mp_interval.hpp"

namespace concur::detail {
using namespace poly;
namespace {

using z3 = std::array<mpz_class, 3>;

z3 sub(const z3& a, const z3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
z3 cross(const z3& a, const z3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
mpz_class dot(const z3& a, const z3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
z3 scaled(const mpz_class& k, const z3& a) { return {k * a[0], k * a[1], k * a[2]}; }

/// The vectors times the lcm of their denominators: integers, same directions.
std::array<z3, 3> integer_vectors(const std::array<const vector_3*, 3>& v, bool common) {
  std::array<z3, 3> out;
  mpz_class l = 1;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!common) l = 1;
    for (const mpq_class& x : *v[i]) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x.get_den_mpz_t());
    if (!common)
      for (std::size_t k = 0; k < 3; ++k) out[i][k] = mpz_class((*v[i])[k] * l);
  }
  if (common)
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < 3; ++k) out[i][k] = mpz_class((*v[i])[k] * l);
  return out;
}

/// The widest coefficient critical_mu works with (bits): beyond, numbers of
/// widely mixed magnitudes (1e-400 beside 1e400) make every later step slow
/// (seconds and hundreds of MB a grasp), so the computation stops with a
/// clear error instead (docs/critical-friction.md).
constexpr std::size_t max_polynomial_bits = 16384;

void check_width(const int_polynomial& p, const char* what, std::size_t limit = max_polynomial_bits) {
  std::size_t bits = 0;
  for (const mpz_class& c : p) bits = std::max(bits, mpz_sizeinbase(c.get_mpz_t(), 2));
  if (bits > limit)
    throw std::invalid_argument(std::string("the ") + what + " polynomial has coefficients of " + std::to_string(bits) +
                                " bits, beyond concur's limit of " + std::to_string(limit) +
                                " for the critical friction coefficient (numbers of widely mixed magnitudes)");
}

}  // namespace

/// The scale directions m_i: 1 for a grasp-wide mu, mu_i for per-contact grasps.
std::array<mpq_class, 3> directions(const grasp& g, friction_parameter& parameter) {
  // Under the pyramid model friction is a cone of given edges, with no
  // coefficient to vary (docs/pyramids.md).
  for (int i = 0; i < 3; ++i)
    if (!g[i].edges.empty())
      throw std::invalid_argument("contacts[" + std::to_string(i) +
                                  "].edges: the critical friction coefficient is defined for circular cones, "
                                  "and this contact has a pyramid");
  bool per_contact = false;
  for (int i = 0; i < 3; ++i) per_contact = per_contact || g[i].friction_coefficient.has_value();
  parameter = per_contact ? friction_parameter::scale : friction_parameter::mu;
  std::array<mpq_class, 3> m;
  for (int i = 0; i < 3; ++i) m[static_cast<std::size_t>(i)] = per_contact ? g.friction_coefficient(i) : mpq_class(1);
  return m;
}

grasp_events events_of(const grasp& g, const std::array<mpq_class, 3>& m, bool parallel) {
  // Positions by one common positive factor, each normal by its own: the
  // directions, the orientation c(a, b) = (a x b) . K and every event are
  // unchanged (docs/critical-friction.md).
  grasp_events out;
  std::array<const vector_3*, 3> pv, nv;
  for (std::size_t i = 0; i < 3; ++i) {
    pv[i] = &g.contacts()[i].position;
    nv[i] = &g.contacts()[i].inward_normal;
  }
  const std::array<z3, 3> r = integer_vectors(pv, true), n = integer_vectors(nv, false);
  std::array<z3, 3> s, w;
  const z3 K = cross(sub(r[1], r[0]), sub(r[2], r[1]));
  const mpz_class kk = dot(K, K);
  auto c = [&](const z3& a, const z3& b) { return dot(cross(a, b), K); };
  std::array<upoly, 3> radicand;
  out.threshold = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const mpz_class c = dot(n[i], K), nn = dot(n[i], n[i]);
    s[i] = sub(scaled(kk, n[i]), scaled(c, K));  // k n - c K: the in-plane part of n, times k = |K|^2
    w[i] = cross(K, n[i]);                       // (K x s) / k: s turned a quarter, shorter
    const mpz_class sn = kk * nn - c * c;        // s . n = |s|^2 / k
    if (sn == 0 || m[i] == 0) {  // the normal along K, or no friction at this contact: never a sector
      out.some_sector_never = true;
      continue;
    }
    // The spec's D_i (docs/design.md 1) with |s|^2 = k sn, |K x s|^2 = k^2 sn
    // and u_i = m_i^2 u, m_i = p/q: D_i k^2 = (sn u_i - c^2) / |n|^2, so
    // d_i = s + sqrt(D_i) (K x s) is a positive multiple of
    // q |n|^2 s + sqrt(R_i) w with R_i(u) = |n|^2 (sn p^2 u - c^2 q^2).
    const mpz_class& p = m[i].get_num();
    const mpz_class& q = m[i].get_den();
    radicand[i] = {-nn * c * c * q * q, nn * sn * p * p};
    trim(radicand[i]);
    s[i] = scaled(q * nn, s[i]);
    mpq_class appears(-radicand[i][0], radicand[i][1]);
    appears.canonicalize();
    out.threshold = std::max(out.threshold, appears);
    out.sources.push_back({friction_event::sector_appears, {static_cast<int>(i) + 1}, radicand[i]});  // R_1 > 0
  }
  if (out.some_sector_never) return out;
  auto edge = [&](int i, int j) { return sub(r[static_cast<std::size_t>(j)], r[static_cast<std::size_t>(i)]); };
  out.radicand = radicand;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      if (i == j) continue;
      const z3 e = edge(static_cast<int>(i), static_cast<int>(j));
      out.edge_alpha[i][j] = c(s[i], e);
      out.edge_beta[i][j] = c(w[i], e);
      if (parallel) out.pair[i][j] = {c(s[i], s[j]), c(w[i], s[j]), c(s[i], w[j]), c(w[i], w[j])};
    }

  // Pinches: a boundary of sector j along the edge towards contact k.
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      if (k == j) continue;
      // (alpha + t beta)(alpha - t beta) = alpha^2 - beta^2 R_j(u), linear:
      // its root is all that is used (no content taken out).
      const z3 e = edge(j, k);
      const mpz_class alpha = c(s[static_cast<std::size_t>(j)], e), beta = c(w[static_cast<std::size_t>(j)], e);
      const upoly& R = radicand[static_cast<std::size_t>(j)];
      upoly x = {alpha * alpha - beta * beta * R[0], -(beta * beta * R[1])};
      trim(x);
      if (!x.empty() && x.back() < 0)
        for (mpz_class& v : x) v = -v;
      out.sources.push_back({friction_event::pinch, {j + 1, k + 1}, x});
    }
  // Three boundary lines concurrent: Delta = 0; its polynomial waits for
  // polynomial_of (the rational events and interval arithmetic settle most
  // grasps without it).
  out.sources.push_back({friction_event::concurrent, {1, 2, 3}, {}, true});
  // Parallel boundary lines of sectors i and j: c(d_i, d_j) = 0.
  for (int i = 0; parallel && i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const auto I = static_cast<std::size_t>(i), J = static_cast<std::size_t>(j);
      multilinear x;
      auto put = [&](unsigned mask, const mpz_class& v) {
        if (v != 0) x[mask] = {v};
      };
      put(0, c(s[I], s[J]));
      put(1u << i, c(w[I], s[J]));
      put(1u << j, c(s[I], w[J]));
      put((1u << i) | (1u << j), c(w[I], w[J]));
      x = norm_in(norm_in(x, i, radicand), j, radicand);
      out.sources.push_back({friction_event::parallel, {i + 1, j + 1}, normalised(x[0])});
      check_width(out.sources.back().polynomial, "parallel-boundary", 4 * max_polynomial_bits);  // degree <= 4
    }
  return out;
}

/// The norm of Delta = c1(e12) c2(e23) c3(e13) - c1(e13) c2(e12) c3(e23)
/// over the 8 sign patterns: the concurrency polynomial P.
static int_polynomial concurrency_polynomial(const grasp_events& ev) {
  auto factor = [&](std::size_t i, std::size_t j, bool reversed) {  // c(d_i, e_ij), or of -e_ij
    const mpz_class a = reversed ? mpz_class(-ev.edge_alpha[i][j]) : ev.edge_alpha[i][j];
    const mpz_class b = reversed ? mpz_class(-ev.edge_beta[i][j]) : ev.edge_beta[i][j];
    return linear_in(static_cast<int>(i), a, b);
  };
  const auto& R = ev.radicand;
  multilinear x = ml_mul(ml_mul(factor(0, 1, false), factor(1, 2, false), R), factor(2, 0, true), R);
  const multilinear second = ml_mul(ml_mul(factor(0, 2, false), factor(1, 0, true), R), factor(2, 1, true), R);
  for (unsigned mask = 0; mask < 8; ++mask) add_to(x[mask], second[mask], true);
  for (int i = 0; i < 3; ++i) x = norm_in(x, i, R);
  return normalised(x[0]);
}

const int_polynomial& polynomial_of(const grasp_events& ev, std::size_t k) {
  const event_source& e = ev.sources[k];
  if (e.pending) {
    e.polynomial = concurrency_polynomial(ev);
    e.pending = false;
    check_width(e.polynomial, "concurrency");
  }
  return e.polynomial;
}

/// Whether interval arithmetic proves Delta nonzero for every sign pattern
/// and every u in [low, high]: no concurrency there, without P.
bool concurrency_excluded(const grasp_events& ev, const mpq_class& low, const mpq_class& high) {
  const long p = 128;
  const mp_interval u = mp_interval::between(low, high, p);
  std::array<std::optional<mp_interval>, 3> t;
  for (std::size_t i = 0; i < 3; ++i) {
    const upoly& r = ev.radicand[i];
    if (r.size() < 2) return false;
    t[i].emplace((mp_interval::of(r[0], p) + mp_interval::of(r[1], p) * u).sqrt());
  }
  // The six factors c(d_i, e) of Delta, each for both boundaries: [factor][sign].
  struct edge_ref {
    std::size_t i, j;
    bool reversed;
  };
  static const edge_ref refs[6] = {{0, 1, false}, {1, 2, false}, {2, 0, true},   // c1(e12) c2(e23) c3(e13)
                                   {0, 2, false}, {1, 0, true},  {2, 1, true}};  // c1(e13) c2(e12) c3(e23)
  std::vector<mp_interval> f;
  f.reserve(12);
  for (const edge_ref& r : refs) {
    const mpz_class a = r.reversed ? mpz_class(-ev.edge_alpha[r.i][r.j]) : ev.edge_alpha[r.i][r.j];
    const mpz_class b = r.reversed ? mpz_class(-ev.edge_beta[r.i][r.j]) : ev.edge_beta[r.i][r.j];
    const mp_interval ia = mp_interval::of(a, p), tb = *t[r.i] * mp_interval::of(b, p);
    f.push_back(ia + tb);
    f.push_back(ia - tb);
  }
  for (int s1 = 0; s1 < 2; ++s1)
    for (int s2 = 0; s2 < 2; ++s2) {
      const mp_interval first = f[static_cast<std::size_t>(0 + s1)] * f[static_cast<std::size_t>(2 + s2)];
      const mp_interval second = f[static_cast<std::size_t>(6 + s1)] * f[static_cast<std::size_t>(8 + s2)];
      for (int s3 = 0; s3 < 2; ++s3) {
        const mp_interval d =
            first * f[static_cast<std::size_t>(4 + s3)] - second * f[static_cast<std::size_t>(10 + s3)];
        if (d.contains_zero()) return false;
      }
    }
  return true;
}

/// The one sign pattern whose condition interval arithmetic cannot prove
/// nonzero, or "" when not exactly one.
std::string name_boundaries(const event_source& e, const real_root& root, const grasp_events& ev) {
  if (e.kind == friction_event::sector_appears) return "";
  real_root x = root;
  for (long prec : {0L, 128L, 512L}) {
    if (prec > 0 && !x.rational) tighten(x, prec);
    const long p = 2 * prec + 192;  // outward rounding keeps it rigorous at any precision
    const mp_interval u = mp_interval::between(x.lower, x.upper, p);
    std::array<std::optional<mp_interval>, 3> t;
    for (std::size_t i = 0; i < 3; ++i) {
      const upoly& r = ev.radicand[i];
      if (r.size() < 2) continue;
      t[i].emplace((mp_interval::of(r[0], p) + mp_interval::of(r[1], p) * u).sqrt());
    }
    auto c = [&](std::size_t i, const mpz_class& alpha, const mpz_class& beta, int sign) {
      const mp_interval tb = *t[i] * mp_interval::of(beta, p);
      return sign > 0 ? mp_interval::of(alpha, p) + tb : mp_interval::of(alpha, p) - tb;
    };
    std::vector<std::string> vanishing;
    if (e.kind == friction_event::pinch) {
      const auto j = static_cast<std::size_t>(e.contacts[0] - 1), k = static_cast<std::size_t>(e.contacts[1] - 1);
      for (int sg : {+1, -1})
        if (c(j, ev.edge_alpha[j][k], ev.edge_beta[j][k], sg).contains_zero()) vanishing.push_back(sg > 0 ? "+" : "-");
    } else if (e.kind == friction_event::concurrent) {
      // Delta = c1(e12) c2(e23) c3(e13) - c1(e13) c2(e12) c3(e23).
      for (int s1 : {+1, -1})
        for (int s2 : {+1, -1})
          for (int s3 : {+1, -1}) {
            const mp_interval d = c(0, ev.edge_alpha[0][1], ev.edge_beta[0][1], s1) *
                                      c(1, ev.edge_alpha[1][2], ev.edge_beta[1][2], s2) *
                                      c(2, -ev.edge_alpha[2][0], -ev.edge_beta[2][0], s3) -
                                  c(0, ev.edge_alpha[0][2], ev.edge_beta[0][2], s1) *
                                      c(1, -ev.edge_alpha[1][0], -ev.edge_beta[1][0], s2) *
                                      c(2, -ev.edge_alpha[2][1], -ev.edge_beta[2][1], s3);
            if (d.contains_zero())
              vanishing.push_back(std::string(s1 > 0 ? "+" : "-") + (s2 > 0 ? "+" : "-") + (s3 > 0 ? "+" : "-"));
          }
    } else {  // parallel: c(d_i, d_j) = c(s_i,s_j) + t_i c(w_i,s_j) + t_j c(s_i,w_j) + t_i t_j c(w_i,w_j)
      const auto i = static_cast<std::size_t>(e.contacts[0] - 1), j = static_cast<std::size_t>(e.contacts[1] - 1);
      const auto& q = ev.pair[i][j];
      for (int si : {+1, -1})
        for (int sj : {+1, -1}) {
          const mp_interval ti = si > 0 ? *t[i] : -*t[i], tj = sj > 0 ? *t[j] : -*t[j];
          const mp_interval d = mp_interval::of(q[0], p) + ti * mp_interval::of(q[1], p) +
                                tj * mp_interval::of(q[2], p) + ti * tj * mp_interval::of(q[3], p);
          if (d.contains_zero()) vanishing.push_back(std::string(si > 0 ? "+" : "-") + (sj > 0 ? "+" : "-"));
        }
    }
    if (vanishing.size() == 1) return vanishing[0];
    if (vanishing.empty() || x.rational) return "";  // cannot be, or two patterns vanish exactly together
  }
  return "";
}

}  // namespace concur::detail
