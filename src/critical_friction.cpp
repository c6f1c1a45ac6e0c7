// The critical friction coefficient: the event polynomials in u = mu^2, their
// real roots, and the exact judge on the gaps between them
// (docs/critical-friction.md).
#include "concur/critical_friction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <mpfr.h>

#include "concur/judge.hpp"
#include "exact/roots.hpp"
#include "halfplane.hpp"
#include "internal.hpp"

namespace concur {

const char* to_string(friction_event e) {
  switch (e) {
    case friction_event::sector_appears: return "sector_appears";
    case friction_event::pinch: return "pinch";
    case friction_event::concurrent: return "concurrent";
    case friction_event::parallel: return "parallel";
  }
  return "?";
}

namespace detail {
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

// ---------------------------------------------------------------------------
// Polynomials in u with integer coefficients, and expressions multilinear in
// t_1, t_2, t_3 (t_i = sqrt(R_i(u))) over them: entry m holds the coefficient
// of prod_{i in m} t_i (m a 3-bit mask).

using upoly = int_polynomial;

void trim(upoly& p) {
  while (!p.empty() && p.back() == 0) p.pop_back();
}
upoly mul(const upoly& a, const upoly& b) {
  if (a.empty() || b.empty()) return {};
  upoly r(a.size() + b.size() - 1, mpz_class(0));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != 0)
      for (std::size_t j = 0; j < b.size(); ++j) mpz_addmul(r[i + j].get_mpz_t(), a[i].get_mpz_t(), b[j].get_mpz_t());
  trim(r);
  return r;
}
void add_to(upoly& a, const upoly& b, bool negate = false) {
  if (a.size() < b.size()) a.resize(b.size(), mpz_class(0));
  for (std::size_t i = 0; i < b.size(); ++i)
    if (negate) a[i] -= b[i];
    else a[i] += b[i];
  trim(a);
}

using multilinear = std::array<upoly, 8>;

multilinear ml_mul(const multilinear& x, const multilinear& y, const std::array<upoly, 3>& radicand) {
  multilinear r;
  for (unsigned m = 0; m < 8; ++m) {
    if (x[m].empty()) continue;
    for (unsigned n = 0; n < 8; ++n) {
      if (y[n].empty()) continue;
      upoly term = mul(x[m], y[n]);
      for (int i = 0; i < 3; ++i)
        if ((m & n) & (1u << i)) term = mul(term, radicand[static_cast<std::size_t>(i)]);  // t_i^2 = R_i(u)
      add_to(r[m ^ n], term);
    }
  }
  return r;
}
/// x over the gcd of its coefficients (a positive factor: the same zeros).
void remove_content(multilinear& x) {
  mpz_class g = 0;
  for (const upoly& p : x)
    for (const mpz_class& c : p) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), c.get_mpz_t());
  if (g > 1)
    for (upoly& p : x)
      for (mpz_class& c : p) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
}
/// x^2, multilinear again (t_j^2 = R_j): each product of two entries once.
multilinear ml_square(const multilinear& x, const std::array<upoly, 3>& radicand) {
  multilinear r;
  for (unsigned m = 0; m < 8; ++m) {
    if (x[m].empty()) continue;
    for (unsigned n = m; n < 8; ++n) {
      if (x[n].empty()) continue;
      upoly term = mul(x[m], x[n]);
      if (n != m)
        for (mpz_class& c : term) c <<= 1;
      for (int i = 0; i < 3; ++i)
        if ((m & n) & (1u << i)) term = mul(term, radicand[static_cast<std::size_t>(i)]);
      add_to(r[m ^ n], term);
    }
  }
  return r;
}
/// x times its conjugate in t_i: free of t_i (up to a positive factor).
/// With x = A + t_i B: A^2 - R_i B^2.
multilinear norm_in(const multilinear& x, int i, const std::array<upoly, 3>& radicand) {
  multilinear a, b;
  const unsigned bit = 1u << i;
  for (unsigned m = 0; m < 8; ++m) {
    if (m & bit) b[m ^ bit] = x[m];
    else a[m] = x[m];
  }
  multilinear r = ml_square(a, radicand);
  const multilinear b2 = ml_square(b, radicand);
  for (unsigned m = 0; m < 8; ++m)
    if (!b2[m].empty()) add_to(r[m], mul(b2[m], radicand[static_cast<std::size_t>(i)]), true);
  remove_content(r);
  return r;
}
/// alpha + t_i beta.
multilinear linear_in(int i, const mpz_class& alpha, const mpz_class& beta) {
  multilinear r;
  if (alpha != 0) r[0] = {alpha};
  if (beta != 0) r[1u << i] = {beta};
  return r;
}

/// Primitive, positive leading coefficient; (u + 1) factors removed (the
/// circular points u = -1: never a critical value).
int_polynomial normalised(upoly z) {
  trim(z);
  if (z.empty()) return {};
  for (;;) {  // synthetic division by (u + 1) while exact
    if (z.size() < 2) break;
    int_polynomial q(z.size() - 1);
    // q_{d-1} = z_d, q_{k-1} = z_k - q_k; the remainder is z_0 - q_0.
    const std::size_t d = z.size() - 1;
    q[d - 1] = z[d];
    for (std::size_t k = d - 1; k >= 1; --k) q[k - 1] = z[k] - q[k];
    if (z[0] - q[0] != 0) break;
    z = std::move(q);
  }
  mpz_class g = 0;
  for (const mpz_class& c : z) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), c.get_mpz_t());
  if (z.back() < 0) g = -g;
  for (mpz_class& c : z) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
  return z;
}

// ---------------------------------------------------------------------------
// The events of one grasp.

struct event_source {
  friction_event kind;
  std::vector<int> contacts;  // 1-based
  /// Its polynomial in u; the concurrency one is computed on first use
  /// (polynomial_of): most grasps never need it.
  mutable int_polynomial polynomial;
  mutable bool pending = false;
};

struct grasp_events {
  bool some_sector_never = false;  ///< s_i = 0 or mu_i = 0: no sector for any scale
  mpq_class threshold;             ///< max_i of the appearance values: no sector below it
  std::vector<event_source> sources;
  // For naming the boundaries of an event: c(s_i, x), c(w_i, x) for x the
  // edges e_ij (edge[i][j]) and the other sectors' s_j, w_j, and R_i(u).
  std::array<std::array<mpz_class, 3>, 3> edge_alpha, edge_beta;  // [i][j]: c(s_i, e_ij), c(w_i, e_ij)
  std::array<std::array<std::array<mpz_class, 4>, 3>, 3> pair;    // [i][j]: c(s_i,s_j), c(w_i,s_j), c(s_i,w_j), c(w_i,w_j)
  std::array<upoly, 3> radicand;
};

/// The scale directions m_i: 1 for a grasp-wide mu, mu_i for per-contact grasps.
std::array<mpq_class, 3> directions(const grasp& g, friction_parameter& parameter) {
  bool per_contact = false;
  for (int i = 0; i < 3; ++i) per_contact = per_contact || g[i].friction_coefficient.has_value();
  parameter = per_contact ? friction_parameter::scale : friction_parameter::mu;
  std::array<mpq_class, 3> m;
  for (int i = 0; i < 3; ++i) m[static_cast<std::size_t>(i)] = per_contact ? g.friction_coefficient(i) : mpq_class(1);
  return m;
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

// ---------------------------------------------------------------------------
// Exact helpers on rationals.

long log2_estimate(const mpq_class& x) {  // within 1 of log2 |x|, x != 0
  return static_cast<long>(mpz_sizeinbase(x.get_num_mpz_t(), 2)) - static_cast<long>(mpz_sizeinbase(x.get_den_mpz_t(), 2));
}

/// Rationals lo <= sqrt(x) <= hi, hi - lo = 2^-k with k ~ bits - log2(sqrt x).
std::pair<mpq_class, mpq_class> sqrt_bounds(const mpq_class& x, unsigned bits) {
  if (x <= 0) return {mpq_class(0), mpq_class(0)};
  const long k = static_cast<long>(bits) + 4 - log2_estimate(x) / 2;
  mpz_class scaled = x.get_num();
  mpz_class den = x.get_den();
  if (k >= 0) scaled <<= static_cast<mp_bitcnt_t>(2 * k);
  else den <<= static_cast<mp_bitcnt_t>(-2 * k);
  mpz_class n;
  mpz_fdiv_q(n.get_mpz_t(), scaled.get_mpz_t(), den.get_mpz_t());
  mpz_class root;
  mpz_sqrt(root.get_mpz_t(), n.get_mpz_t());
  mpq_class lo(root), hi(root + 1);
  if (k >= 0) {
    mpq_div_2exp(lo.get_mpq_t(), lo.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
    mpq_div_2exp(hi.get_mpq_t(), hi.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
  } else {
    mpq_mul_2exp(lo.get_mpq_t(), lo.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
    mpq_mul_2exp(hi.get_mpq_t(), hi.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
  }
  return {lo, hi};
}

bool is_square(const mpq_class& x, mpq_class* root) {
  if (x < 0) return false;
  if (!mpz_perfect_square_p(x.get_num_mpz_t()) || !mpz_perfect_square_p(x.get_den_mpz_t())) return false;
  mpz_class a, b;
  mpz_sqrt(a.get_mpz_t(), x.get_num_mpz_t());
  mpz_sqrt(b.get_mpz_t(), x.get_den_mpz_t());
  *root = mpq_class(a, b);
  root->canonicalize();
  return true;
}

/// The simplest rational (smallest denominator, then numerator) in the open
/// interval (lo, hi), 0 <= lo < hi (continued fractions).
mpq_class simplest_between(const mpq_class& lo, const mpq_class& hi) {
  // Over integer pairs (no gcd on the way): lo = a/b, hi = c/d.
  mpz_class a = lo.get_num(), b = lo.get_den(), c = hi.get_num(), d = hi.get_den();
  // Convergents h/k of the continued fraction [t0; t1, ...].
  mpz_class h = 1, h1 = 0, k = 0, k1 = 1, fl, t, r;
  auto push = [&](const mpz_class& term) {
    t = term * h + h1;
    h1 = h;
    h = t;
    t = term * k + k1;
    k1 = k;
    k = t;
  };
  for (;;) {  // x = fl + 1 / x', x' in (1 / (hi - fl), 1 / (lo - fl))
    mpz_fdiv_q(fl.get_mpz_t(), a.get_mpz_t(), b.get_mpz_t());
    if ((fl + 1) * d < c) {  // an integer lies inside
      push(fl + 1);
      break;
    }
    push(fl);
    const mpz_class ra = a - fl * b, rc = c - fl * d;  // lo - fl = ra / b, hi - fl = rc / d
    if (ra == 0) {  // x' in (d / rc, inf)
      mpz_fdiv_q(r.get_mpz_t(), d.get_mpz_t(), rc.get_mpz_t());
      push(r + 1);
      break;
    }
    a = d;  // next lo = d / rc
    c = b;  // next hi = b / ra
    b = rc;
    d = ra;
  }
  mpq_class x(h, k);  // convergents are in lowest terms
  return x;
}

double nearest_or_inf(const mpq_class& x) {
  try {
    return nearest_double(x, "critical value");
  } catch (const std::invalid_argument&) {
    return HUGE_VAL;  // beyond binary64
  }
}

/// p(x) and p'(x) in MPFR at the precision of x.
void evaluate(const int_polynomial& p, const mpfr_t x, mpfr_t value, mpfr_t derivative) {
  mpfr_set_ui(value, 0, MPFR_RNDN);
  mpfr_set_ui(derivative, 0, MPFR_RNDN);
  for (std::size_t k = p.size(); k-- > 0;) {
    mpfr_mul(derivative, derivative, x, MPFR_RNDN);
    mpfr_add(derivative, derivative, value, MPFR_RNDN);
    mpfr_mul(value, value, x, MPFR_RNDN);
    mpfr_add_z(value, value, p[k].get_mpz_t(), MPFR_RNDN);
  }
}

/// Whether the isolated root is rational, and then which: Newton's method in
/// MPFR at doubling precisions proposes the simplest rational near the root,
/// and the exact sign of p there decides.  A rational root n/d of the
/// primitive p has d | lead(p) and n | p(0), so at a precision beyond four
/// times their bits the proposal is the root whenever it is rational.
std::optional<mpq_class> rational_root(const real_root& root) {
  const int_polynomial& p = root.polynomial;
  const long height = static_cast<long>(
      std::max(mpz_sizeinbase(p.back().get_mpz_t(), 2), mpz_sizeinbase(p.front().get_mpz_t(), 2)));
  const long enough = 4 * height + 64;
  mpfr_t x, v, d, t;
  mpfr_inits2(128, x, v, d, t, static_cast<mpfr_ptr>(nullptr));
  mpq_class mid = (root.lower + root.upper) / 2;
  mpfr_set_q(x, mid.get_mpq_t(), MPFR_RNDN);
  std::optional<mpq_class> found, previous;
  for (long prec = 128; !found; prec *= 2) {
    mpfr_prec_round(x, prec, MPFR_RNDN);
    mpfr_set_prec(v, prec);
    mpfr_set_prec(d, prec);
    mpfr_set_prec(t, prec);
    const int steps = prec == 128 ? 8 : 2;  // quadratic: twice the digits a step, once converged
    for (int step = 0; step < steps; ++step) {
      evaluate(p, x, v, d);
      if (mpfr_zero_p(d) || !mpfr_number_p(v)) break;
      mpfr_div(t, v, d, MPFR_RNDN);
      mpfr_sub(x, x, t, MPFR_RNDN);
    }
    mpq_class near;
    mpfr_get_q(near.get_mpq_t(), x);
    if (near >= root.lower && near <= root.upper) {
      // The simplest rational within a relative 2^-(prec/2) of x.
      mpq_class radius = abs(near) / mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(prec / 2));
      const mpq_class candidate = near <= 0 ? mpq_class(0) : simplest_between(near - radius, near + radius);
      // Tested exactly once the proposal is stable (the same at two precisions).
      if (previous && *previous == candidate && candidate >= root.lower && candidate <= root.upper &&
          sign_at(p, candidate) == 0)
        found = candidate;
      previous = candidate;
    } else {
      mpfr_set_q(x, mid.get_mpq_t(), MPFR_RNDN);  // Newton left the interval: start again from its middle
    }
    if ((prec > enough && prec >= 256) || prec >= 4096) break;  // two precisions at least: the proposal must be stable
  }
  mpfr_clears(x, v, d, t, static_cast<mpfr_ptr>(nullptr));
  return found;
}

/// Turns an isolated root into the public description (events added by the caller).
critical_value describe(real_root root) {
  // A useful interval: relatively 2^-64 narrow (still isolating); it also
  // starts the rational test's Newton iteration next to the root.
  for (int step = 0; !root.rational && step < 20000; ++step) {
    if (root.lower > 0 && log2_estimate(mpq_class((root.upper - root.lower) / root.lower)) < -64) break;
    bisect(root);
  }
  if (!root.rational)
    if (const std::optional<mpq_class> r = rational_root(root)) {
      root.rational = true;
      root.lower = root.upper = *r;
      root.polynomial = {-r->get_num(), r->get_den()};
    }
  critical_value v;
  v.polynomial = root.polynomial;
  v.lower = root.lower;
  v.upper = root.upper;
  if (root.rational) {
    v.rational_value = root.lower;
    mpq_class m;
    if (is_square(root.lower, &m)) v.mu = m;
  }
  if (v.mu) {
    v.approx = nearest_or_inf(*v.mu);
  } else {
    v.approx = HUGE_VAL;
    for (unsigned bits = 64; bits <= 1u << 14; bits *= 2) {
      const auto [lo, hi] = v.mu_bounds(bits);
      const double a = nearest_or_inf(lo), b = nearest_or_inf(hi);
      if (a == b) {
        v.approx = a;
        break;
      }
      v.approx = a;  // faithful at least; refined further
    }
  }
  return v;
}

critical_value infinite_value() {
  critical_value v;
  v.infinite = true;
  v.approx = HUGE_VAL;
  return v;
}

/// The rational parameter whose square lies strictly between the roots a and
/// b (b null: above a; a null: between 0 and b), the simplest one.
mpq_class sample_between(const real_root* a, const real_root* b) {
  real_root x = a ? *a : real_root{}, y = b ? *b : real_root{};
  if (a && b)
    while (!(x.upper < y.lower)) {  // separate the intervals (distinct roots)
      if (x.upper - x.lower >= y.upper - y.lower) bisect(x);
      else bisect(y);
    }
  const mpq_class low = a ? x.upper : mpq_class(0);  // a <= low
  for (unsigned bits = 8;; bits *= 2) {
    // lam with low < lam^2 < high.
    mpq_class lam_low = sqrt_bounds(low, bits).second;  // lam_low^2 >= low
    if (!b) {
      mpz_class c;
      mpz_cdiv_q(c.get_mpz_t(), lam_low.get_num_mpz_t(), lam_low.get_den_mpz_t());
      mpq_class lam(c);
      if (lam * lam <= low) lam += 1;
      return lam;
    }
    const mpq_class lam_high = sqrt_bounds(y.lower, bits).first;  // lam_high^2 <= b.lower
    if (lam_high > 0 && lam_low == 0) lam_low = lam_high / 2;        // no root below: (0, b)
    if (lam_low < lam_high) {
      mpq_class lam = simplest_between(lam_low, lam_high);
      if (lam * lam > low && lam * lam < y.lower) return lam;
    }
    if (bits > 1u << 16) throw std::logic_error("critical_mu: no rational between two critical values");
  }
}

/// Descartes' rule of signs on (a, b), 0 <= a < b: the sign variations of
/// (1 + x)^d p((a + b x) / (1 + x)), an upper bound on the number of roots of
/// p in the open interval (with their multiplicities) of the same parity.
/// 0 proves there is none.  Exact (integer Taylor shifts).
int sign_variations(const int_polynomial& p, const mpq_class& a, const mpq_class& b) {
  const std::size_t d = p.size() - 1;
  const mpz_class& an = a.get_num();
  const mpz_class& ad = a.get_den();
  // P1(z) = ad^d p(z / ad), then P2(z) = P1(z + an) = ad^d p(a + z / ad).
  std::vector<mpz_class> c(p.size());
  mpz_class power = 1;
  for (std::size_t k = d + 1; k-- > 0;) {
    c[k] = p[k] * power;
    power *= ad;
  }
  if (an != 0)
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t j = d; j-- > i;) mpz_addmul(c[j].get_mpz_t(), an.get_mpz_t(), c[j + 1].get_mpz_t());
  // u in (a, b) <=> z in (0, H), H = ad (b - a) = hn / hd; R(y) = hd^d P2(H y).
  mpq_class h = ad * (b - a);
  h.canonicalize();
  const mpz_class& hn = h.get_num();
  const mpz_class& hd = h.get_den();
  mpz_class up = 1, down = 1;
  for (std::size_t k = 0; k <= d; ++k) {
    c[k] *= up;
    up *= hn;
  }
  for (std::size_t k = d + 1; k-- > 0;) {
    c[k] *= down;
    down *= hd;
  }
  // T(x) = (1 + x)^d R(1 / (1 + x)): reversed, then shifted by 1.
  std::reverse(c.begin(), c.end());
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = d; j-- > i;) c[j] += c[j + 1];
  int changes = 0, last = 0;
  for (const mpz_class& x : c) {
    const int sg = sgn(x);
    if (sg == 0) continue;
    if (last != 0 && sg != last) ++changes;
    last = sg;
  }
  return changes;
}

/// A rational bound above every real root of p (Cauchy: 1 + max |c_k / c_d|).
mpq_class root_bound(const int_polynomial& p) {
  mpq_class m = 0;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) m = std::max(m, mpq_class(abs(p[k]), abs(p.back())));
  return m + 1;
}

/// The grasp at parameter lam: mu = lam, or every coefficient times lam.
grasp at_parameter(const grasp& g, friction_parameter parameter, const mpq_class& lam) {
  std::array<contact, 3> contacts = g.contacts();
  if (parameter == friction_parameter::scale) {
    for (int i = 0; i < 3; ++i) contacts[static_cast<std::size_t>(i)].friction_coefficient = lam * g.friction_coefficient(i);
    return grasp(contacts, lam * g.friction_coefficient());
  }
  return grasp(contacts, lam);
}

bool polygon_is_2d(const grasp& g) {
  const prepared pr(g);
  if (!pr.all_sectors_exist()) return false;
  return intersect(pr, sector_lines(), true).kind == polygon_kind::polygon;
}

struct candidate_set {
  std::vector<real_root> roots;
  grasp_events events;
};

/// The first candidate after which `holds` is true (bisection: holds is
/// monotone), as a critical value, or infinity.
/// The index (into set.roots) of the first candidate after which `holds` is
/// true (bisection: holds is monotone), or none: never.
template <class Holds>
std::optional<std::size_t> first_true(const grasp& g, friction_parameter parameter, const candidate_set& set,
                                      const std::vector<std::size_t>& candidates, Holds&& holds, int& judgments) {
  if (candidates.empty()) return std::nullopt;
  // gap k is (c_k, c_{k+1}); the last is (c_last, inf).  Find the first true.
  auto gap_holds = [&](std::size_t k) {
    const real_root* a = &set.roots[candidates[k]];
    const real_root* b = k + 1 < candidates.size() ? &set.roots[candidates[k + 1]] : nullptr;
    ++judgments;
    return holds(at_parameter(g, parameter, sample_between(a, b)));
  };
  std::size_t lo = 0, hi = candidates.size();  // answer in [lo, hi]; hi = none
  if (!gap_holds(candidates.size() - 1)) return std::nullopt;
  hi = candidates.size() - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (gap_holds(mid)) hi = mid;
    else lo = mid + 1;
  }
  return candidates[lo];
}

/// A closed interval of MPFR numbers with outward rounding: enough to prove a
/// value nonzero at an isolated root (naming the boundaries of an event).
class mp_interval {
 public:
  explicit mp_interval(long prec) {
    mpfr_init2(lo_, prec);
    mpfr_init2(hi_, prec);
  }
  mp_interval(const mp_interval& o) : mp_interval(mpfr_get_prec(o.lo_)) {
    mpfr_set(lo_, o.lo_, MPFR_RNDD);
    mpfr_set(hi_, o.hi_, MPFR_RNDU);
  }
  mp_interval& operator=(const mp_interval&) = delete;
  ~mp_interval() {
    mpfr_clear(lo_);
    mpfr_clear(hi_);
  }
  static mp_interval of(const mpz_class& z, long prec) {
    mp_interval r(prec);
    mpfr_set_z(r.lo_, z.get_mpz_t(), MPFR_RNDD);
    mpfr_set_z(r.hi_, z.get_mpz_t(), MPFR_RNDU);
    return r;
  }
  static mp_interval between(const mpq_class& a, const mpq_class& b, long prec) {
    mp_interval r(prec);
    mpfr_set_q(r.lo_, a.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(r.hi_, b.get_mpq_t(), MPFR_RNDU);
    return r;
  }
  friend mp_interval operator+(const mp_interval& a, const mp_interval& b) {
    mp_interval r(mpfr_get_prec(a.lo_));
    mpfr_add(r.lo_, a.lo_, b.lo_, MPFR_RNDD);
    mpfr_add(r.hi_, a.hi_, b.hi_, MPFR_RNDU);
    return r;
  }
  friend mp_interval operator-(const mp_interval& a) {
    mp_interval r(mpfr_get_prec(a.lo_));
    mpfr_neg(r.lo_, a.hi_, MPFR_RNDD);
    mpfr_neg(r.hi_, a.lo_, MPFR_RNDU);
    return r;
  }
  friend mp_interval operator-(const mp_interval& a, const mp_interval& b) { return a + (-b); }
  friend mp_interval operator*(const mp_interval& a, const mp_interval& b) {
    const long prec = mpfr_get_prec(a.lo_);
    mp_interval r(prec);
    mpfr_t t;
    mpfr_init2(t, prec);
    bool first = true;
    for (const auto* x : {&a.lo_, &a.hi_})
      for (const auto* y : {&b.lo_, &b.hi_}) {
        mpfr_mul(t, *x, *y, MPFR_RNDD);
        if (first || mpfr_less_p(t, r.lo_)) mpfr_set(r.lo_, t, MPFR_RNDD);
        mpfr_mul(t, *x, *y, MPFR_RNDU);
        if (first || mpfr_greater_p(t, r.hi_)) mpfr_set(r.hi_, t, MPFR_RNDU);
        first = false;
      }
    mpfr_clear(t);
    return r;
  }
  /// sqrt(max(x, 0)): the radicands are >= 0 at the values named.
  mp_interval sqrt() const {
    mp_interval r(mpfr_get_prec(lo_));
    if (mpfr_sgn(lo_) <= 0) mpfr_set_ui(r.lo_, 0, MPFR_RNDD);
    else mpfr_sqrt(r.lo_, lo_, MPFR_RNDD);
    if (mpfr_sgn(hi_) <= 0) mpfr_set_ui(r.hi_, 0, MPFR_RNDU);
    else mpfr_sqrt(r.hi_, hi_, MPFR_RNDU);
    return r;
  }
  bool contains_zero() const { return mpfr_sgn(lo_) <= 0 && mpfr_sgn(hi_) >= 0; }

 private:
  mpfr_t lo_, hi_;
};

/// Narrows an isolated root's interval to about 2^-bits relative: Newton's
/// method in MPFR proposes, and exact signs of the polynomial at the new ends
/// (a sign change inside the isolating interval) certify; unchanged when
/// they do not.
void tighten(real_root& x, long bits) {
  const int_polynomial& p = x.polynomial;
  mpfr_t z, v, d, t;
  mpfr_inits2(bits + 64, z, v, d, t, static_cast<mpfr_ptr>(nullptr));
  const mpq_class mid = (x.lower + x.upper) / 2;
  mpfr_set_q(z, mid.get_mpq_t(), MPFR_RNDN);
  for (int step = 0; step < 40; ++step) {
    evaluate(p, z, v, d);
    if (mpfr_zero_p(d) || !mpfr_number_p(v)) break;
    mpfr_div(t, v, d, MPFR_RNDN);
    mpfr_sub(z, z, t, MPFR_RNDN);
    if (mpfr_zero_p(t) || mpfr_get_exp(t) < mpfr_get_exp(z) - bits) break;
  }
  mpq_class c;
  mpfr_get_q(c.get_mpq_t(), z);
  mpq_class r = abs(c) / mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(bits));
  mpfr_clears(z, v, d, t, static_cast<mpfr_ptr>(nullptr));
  if (r == 0) return;
  const mpq_class lo = c - r, hi = c + r;
  if (lo < x.lower || hi > x.upper) return;
  const int a = sign_at(p, lo), b = sign_at(p, hi);
  if (a != 0 && b != 0 && a != b) {
    x.lower = lo;
    x.upper = hi;
  }
}

/// The norm of Delta = c1(e12) c2(e23) c3(e13) - c1(e13) c2(e12) c3(e23)
/// over the 8 sign patterns: the concurrency polynomial P.
int_polynomial concurrency_polynomial(const grasp_events& ev) {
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

/// Which boundaries take part in event `e` at the root `root` (see
/// friction_event_info::boundaries): the one sign pattern whose condition
/// interval arithmetic cannot prove nonzero, or "" when not exactly one.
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

void add_events(critical_value& v, const real_root& root, const grasp_events& events,
                const std::vector<friction_event>& allowed) {
  std::vector<int> sources = root.sources;
  std::sort(sources.begin(), sources.end());  // in the order of the sources: appearances, pinches, ...
  // The boundaries are named at v's (refined) description of the value.
  const real_root at{v.polynomial, v.lower, v.upper, v.rational_value.has_value(), {}};
  for (int s : sources) {
    const event_source& e = events.sources[static_cast<std::size_t>(s)];
    if (std::find(allowed.begin(), allowed.end(), e.kind) != allowed.end())
      v.events.push_back({e.kind, e.contacts, name_boundaries(e, v.infinite ? root : at, events)});
  }
}

candidate_set candidates_of(const grasp& g, const std::array<mpq_class, 3>& m, const mpq_class* at_least,
                            bool parallel = true) {
  candidate_set set;
  set.events = events_of(g, m, parallel);
  if (set.events.some_sector_never) return set;
  std::vector<int_polynomial> polys;
  for (std::size_t k = 0; k < set.events.sources.size(); ++k) polys.push_back(polynomial_of(set.events, k));
  set.roots = real_roots(polys, at_least ? *at_least : set.events.threshold);
  return set;
}

std::vector<std::size_t> candidates_for(const candidate_set& set, const std::vector<friction_event>& allowed) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < set.roots.size(); ++k)
    for (int s : set.roots[k].sources)
      if (std::find(allowed.begin(), allowed.end(), set.events.sources[static_cast<std::size_t>(s)].kind) !=
          allowed.end()) {
        out.push_back(k);
        break;
      }
  return out;
}

const std::vector<friction_event> force_closure_events = {friction_event::sector_appears, friction_event::pinch,
                                                          friction_event::concurrent};
const std::vector<friction_event> all_events = {friction_event::sector_appears, friction_event::pinch,
                                                friction_event::concurrent, friction_event::parallel};

/// The critical value for the events of `allowed` and the monotone verdict
/// `holds`.  First only the rational events: the exact judge on the gaps
/// between them brackets the value, and when Descartes' rule shows that no
/// other event polynomial has a root in the bracket, the rational event in it
/// is the value (or, above every rational event, infinity).  Otherwise every
/// candidate is isolated (`full`, CGAL's algebraic kernel) and the gaps
/// between them are judged.
template <class Holds, class Full>
critical_value critical_value_for(const grasp& g, friction_parameter parameter, const grasp_events& ev,
                                  const std::vector<friction_event>& allowed, Holds&& holds, Full&& full,
                                  int& judgments) {
  auto is_allowed = [&](const event_source& e) {
    return std::find(allowed.begin(), allowed.end(), e.kind) != allowed.end();
  };
  std::vector<real_root> rationals;
  std::vector<const int_polynomial*> others;
  std::vector<int> other_sources;
  std::optional<std::size_t> concurrency;  // its source, while its polynomial waits
  for (std::size_t k = 0; k < ev.sources.size(); ++k) {
    const event_source& e = ev.sources[k];
    if (!is_allowed(e)) continue;
    if (e.pending) {
      concurrency = k;
      continue;
    }
    if (e.polynomial.size() < 2) continue;
    if (e.polynomial.size() > 2) {
      others.push_back(&e.polynomial);
      other_sources.push_back(static_cast<int>(k));
      continue;
    }
    mpq_class v(-e.polynomial[0], e.polynomial[1]);
    v.canonicalize();
    if (v < ev.threshold) continue;
    rationals.push_back({{-v.get_num(), v.get_den()}, v, v, true, {static_cast<int>(k)}});
  }
  std::sort(rationals.begin(), rationals.end(), [](const real_root& a, const real_root& b) { return a.lower < b.lower; });
  std::vector<real_root> merged;
  for (real_root& r : rationals) {
    if (!merged.empty() && merged.back().lower == r.lower) merged.back().sources.push_back(r.sources[0]);
    else merged.push_back(std::move(r));
  }
  if (!merged.empty()) {
    // Gap k: (merged[k], merged[k + 1]), the last to infinity.
    std::vector<std::optional<mpq_class>> sample(merged.size());
    auto gap_holds = [&](std::size_t k) {
      const real_root* b = k + 1 < merged.size() ? &merged[k + 1] : nullptr;
      sample[k] = sample_between(&merged[k], b);
      ++judgments;
      return holds(at_parameter(g, parameter, *sample[k]));
    };
    std::size_t lo = 0, hi = merged.size();  // the first true gap is in [lo, hi); hi: none
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (gap_holds(mid)) hi = mid;
      else lo = mid + 1;
    }
    const std::size_t first = lo;
    auto square = [](const mpq_class& x) { return mpq_class(x * x); };
    // The bracket: the value lies in [low, high); `holds` is false at low
    // (or low is the lowest candidate itself) and true at high.
    std::optional<mpq_class> low, high;
    std::optional<real_root> inside;  // the one rational candidate in [low, high), if any
    bool low_is_candidate = false;
    if (first < merged.size()) {
      if (first > 0 && !sample[first - 1])  // false by monotonicity: only a bracket end
        sample[first - 1] = sample_between(&merged[first - 1], &merged[first]);
      low = first == 0 ? merged[0].lower : square(*sample[first - 1]);
      low_is_candidate = first == 0;
      high = square(*sample[first]);
      inside = merged[first];
    } else if (!others.empty() || concurrency) {
      // Not above every rational event: infinity unless another event
      // polynomial has a root above, where `holds` then becomes true.
      if (concurrency) {
        const int_polynomial& P = polynomial_of(ev, *concurrency);
        if (P.size() >= 2) {
          others.push_back(&P);
          other_sources.push_back(static_cast<int>(*concurrency));
        }
        concurrency.reset();
      }
      if (!sample.back()) sample.back() = sample_between(&merged.back(), nullptr);
      low = square(*sample.back());
      mpq_class bound = *low + 1;
      for (const int_polynomial* p : others) bound = std::max(bound, root_bound(*p));
      mpq_class lam = sqrt_bounds(bound, 8).second;
      if (lam * lam <= bound) lam += 1;
      ++judgments;
      if (!holds(at_parameter(g, parameter, lam))) return infinite_value();  // above every candidate: never
      high = lam * lam;
    } else {
      return infinite_value();
    }
    // Most often the rational event inside is the value: the judge just
    // above it (and just below, unless it is the bracket's end) shrinks the
    // bracket to a relative 2^-24 around it in one or two judgments.
    if (inside) {
      const mpq_class& r = inside->lower;
      auto probe = [&](const mpq_class& u_target, bool above) {
        // A rational lambda with lambda^2 on the given side of r, within the bracket.
        const mpq_class lam = above ? sqrt_bounds(u_target, 40).second : sqrt_bounds(u_target, 40).first;
        const mpq_class u = lam * lam;
        if (!(*low < u && u < *high) || (above ? !(u > r) : !(u < r))) return;
        ++judgments;
        if (holds(at_parameter(g, parameter, lam))) {
          high = u;
        } else {
          low = u;
          low_is_candidate = false;
        }
      };
      const mpq_class eps = r / mpq_class(mpz_class(1) << 24);
      if (r > 0) {
        probe(r + eps, true);
        if (!low_is_candidate && *high <= r + 2 * eps) probe(r - eps, false);
      }
      if (!(*low <= r && r < *high)) inside.reset();
    }
    // Narrow the bracket (exact judge at rationals inside it) until Descartes'
    // rule shows what it holds: only the rational candidate, or one simple
    // root of one event polynomial and no rational candidate.
    for (int round = 0; round < 24; ++round) {
      // Concurrency is ruled out of the bracket by interval arithmetic, or
      // (after a few narrowings, or when no rational event is inside) its
      // polynomial joins the others.
      bool clear = !concurrency || (inside && concurrency_excluded(ev, *low, *high));
      // Narrowing helps only when no concurrency sits on the rational event
      // itself (exactly degenerate grasps): tested there first.
      const bool hopeless = !clear && inside && round == 0 && !concurrency_excluded(ev, inside->lower, inside->lower);
      if (!clear && (!inside || round >= 6 || hopeless)) {
        const int_polynomial& P = polynomial_of(ev, *concurrency);
        if (P.size() >= 2) {
          others.push_back(&P);
          other_sources.push_back(static_cast<int>(*concurrency));
        }
        concurrency.reset();
        clear = true;
      }
      int total = 0, which = -1;
      bool root_at_low = false;
      for (std::size_t k = 0; k < others.size(); ++k) {
        if (!low_is_candidate && sign_at(*others[k], *low) == 0) root_at_low = true;
        const int v = sign_variations(*others[k], *low, *high);
        total += v;
        if (v > 0) which = static_cast<int>(k);
      }
      if (root_at_low) break;  // a candidate on the bracket's end: the full isolation decides
      if (clear && total == 0 && inside) {
        real_root& r = *inside;
        for (std::size_t k = 0; k < others.size(); ++k)  // a polynomial vanishing at the value itself
          if (sign_at(*others[k], r.lower) == 0) r.sources.push_back(other_sources[k]);
        critical_value v = describe(r);
        add_events(v, r, ev, allowed);
        return v;
      }
      if (clear && total == 1 && !inside) {
        // Exactly one root in (low, high), a simple one, of polynomial `which`.
        real_root r{squarefree(*others[static_cast<std::size_t>(which)]), *low, *high, false,
                    {other_sources[static_cast<std::size_t>(which)]}};
        critical_value v = describe(r);
        add_events(v, r, ev, allowed);
        return v;
      }
      if (clear && total == 0 && !inside) break;  // nothing in the bracket: cannot be; the full isolation decides
      // Split at a rational parameter whose square lies inside.
      const mpq_class a = sqrt_bounds(*low, 64).second, b = sqrt_bounds(*high, 64).first;
      if (!(a < b)) break;
      const mpq_class lam = simplest_between(a + (b - a) / 4, b - (b - a) / 4);  // near the middle, short
      ++judgments;
      if (holds(at_parameter(g, parameter, lam))) {
        high = lam * lam;
      } else {
        low = lam * lam;
        low_is_candidate = false;
      }
      if (inside && !(*low <= inside->lower && inside->lower < *high)) inside.reset();
    }
  }
  const candidate_set& set = full();
  const std::vector<std::size_t> candidates = candidates_for(set, allowed);
  const std::optional<std::size_t> root = first_true(g, parameter, set, candidates, holds, judgments);
  if (!root) return infinite_value();
  critical_value v = describe(set.roots[*root]);
  add_events(v, set.roots[*root], set.events, allowed);
  return v;
}

profile_verdicts verdicts_at(const grasp& g) {
  const judge_result r = judge(g, judge_settings{false});
  return {r.criterion.verdict, r.polygons.concurrent.kind, r.polygons.concurrent.bounded, r.forces.force_closure};
}

bool operator==(const profile_verdicts& a, const profile_verdicts& b) {
  return a.criterion == b.criterion && a.kind == b.kind && a.bounded == b.bounded && a.force_closure == b.force_closure;
}

}  // namespace
}  // namespace detail

std::pair<rational, rational> critical_value::mu_bounds(unsigned bits) const {
  if (infinite) throw std::logic_error("critical_value::mu_bounds: the value is infinite");
  if (mu) return {*mu, *mu};
  detail::real_root r{polynomial, lower, upper, rational_value.has_value(), {}};
  // Refine u until its interval is relatively 2^-(bits + 2) narrow.
  for (;;) {
    if (r.rational || r.upper == 0) break;
    const mpq_class width = r.upper - r.lower;
    if (r.lower > 0) {
      mpq_class rel = width / r.lower;
      if (rel == 0 || detail::log2_estimate(rel) < -static_cast<long>(bits) - 3) break;
    }
    detail::bisect(r);
  }
  const auto lo = detail::sqrt_bounds(r.lower, bits + 2).first;
  const auto hi = detail::sqrt_bounds(r.upper, bits + 2).second;
  return {lo, hi};
}

namespace {

/// x > 0 rounded to `digits` significant decimal digits: mantissa and exponent.
std::pair<mpz_class, long> decimal_round(const mpq_class& x, int digits) {
  long e = static_cast<long>(static_cast<double>(detail::log2_estimate(x)) * 0.30102999566398) - 1;
  auto power = [](long k) {
    mpz_class p;
    mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(k < 0 ? -k : k));
    return p;
  };
  for (;;) {
    const long shift = digits - 1 - e;
    mpq_class scaled = x;
    if (shift >= 0) scaled *= mpq_class(power(shift));
    else scaled /= mpq_class(power(-shift));
    // round half up
    mpq_class half = scaled + mpq_class(1, 2);
    mpz_class m;
    mpz_fdiv_q(m.get_mpz_t(), half.get_num_mpz_t(), half.get_den_mpz_t());
    if (m >= power(digits)) {
      ++e;
      continue;
    }
    if (m < power(digits - 1)) {
      --e;
      continue;
    }
    return {m, e};
  }
}

}  // namespace

std::string critical_value::mu_decimal(int digits) const {
  if (infinite) return "inf";
  digits = std::clamp(digits, 1, 10000);
  for (unsigned bits = 64;; bits *= 2) {
    const auto [lo, hi] = mu_bounds(bits + static_cast<unsigned>(digits * 4));
    if (hi == 0) return "0";
    if (lo == 0 && !mu) continue;
    const auto a = decimal_round(lo > 0 ? lo : hi, digits), b = decimal_round(hi, digits);
    if (a == b || bits > (1u << 16)) {
      std::string m = a.first.get_str();
      std::string out = m.substr(0, 1);
      if (m.size() > 1) out += "." + m.substr(1);
      return out + "e" + std::to_string(a.second);
    }
  }
}

critical_friction critical_mu(const grasp& g, const critical_options& options) {
  using namespace detail;
  critical_friction out;
  const std::array<mpq_class, 3> m = directions(g, out.parameter);
  const grasp_events events = events_of(g, m, options.polygon);
  if (events.some_sector_never) {
    out.force_closure = infinite_value();
    out.polygon = infinite_value();
    return out;
  }
  std::optional<candidate_set> full;  // every candidate isolated, on first need
  auto full_set = [&]() -> const candidate_set& {
    if (!full) {
      full.emplace();
      full->events = events;
      std::vector<int_polynomial> polys;
      for (std::size_t k = 0; k < events.sources.size(); ++k) polys.push_back(polynomial_of(events, k));
      full->roots = real_roots(polys, events.threshold);
    }
    return *full;
  };
  out.force_closure = critical_value_for(
      g, out.parameter, events, force_closure_events,
      [](const grasp& x) { return decide_force_closure(x).force_closure; }, full_set, out.judgments);
  out.polygon = options.polygon ? critical_value_for(g, out.parameter, events, all_events, polygon_is_2d, full_set,
                                                     out.judgments)
                                : infinite_value();
  return out;
}

double friction_margin(const grasp& g, const critical_friction& c) {
  const critical_value& v = c.force_closure;
  const mpq_class given = c.parameter == friction_parameter::scale ? mpq_class(1) : g.friction_coefficient();
  if (v.infinite) return 0;
  if (v.rational_value && *v.rational_value == 0) return given > 0 ? HUGE_VAL : 0.0;
  if (given == 0) return 0;
  if (v.mu) return detail::nearest_or_inf(given / *v.mu);
  for (unsigned bits = 64;; bits *= 2) {
    const auto [lo, hi] = v.mu_bounds(bits);
    if (lo == 0) continue;
    const double a = detail::nearest_or_inf(given / hi), b = detail::nearest_or_inf(given / lo);
    if (a == b || bits > (1u << 14)) return a;
  }
}

namespace {
int compare_sample(const critical_value& c, double x) {  // sign(x - mu*), exactly
  if (c.infinite) return -1;
  if (!(x > 0)) return (c.rational_value && *c.rational_value == 0 && x == 0) ? 0 : -1;
  const mpq_class q = exact_value(x, "sample");
  const mpq_class u = q * q;
  if (c.rational_value) return sgn(u - *c.rational_value);
  detail::real_root r{c.polynomial, c.lower, c.upper, false, {}};
  for (;;) {
    if (u < r.lower) return -1;
    if (u > r.upper) return 1;
    if (r.rational) return sgn(u - r.lower);
    if (detail::sign_at(r.polynomial, u) == 0) return 0;
    detail::bisect(r);
  }
}
}  // namespace

double probability_normal(const critical_value& c, double mean, double sd) {
  if (c.infinite) return 0;
  if (!(sd > 0)) throw std::invalid_argument("sd: must be > 0");
  return 0.5 * std::erfc((c.approx - mean) / (sd * std::sqrt(2.0)));
}

double probability_uniform(const critical_value& c, double low, double high) {
  if (!(low < high)) throw std::invalid_argument("uniform: low must be < high");
  if (c.infinite) return 0;
  const double p = (high - c.approx) / (high - low);
  return std::clamp(p, 0.0, 1.0);
}

double probability_samples(const critical_value& c, const std::vector<double>& samples) {
  if (samples.empty()) throw std::invalid_argument("samples: empty");
  std::size_t above = 0;
  for (double x : samples) {
    if (!std::isfinite(x)) throw std::invalid_argument("samples: not finite");
    if (compare_sample(c, x) > 0) ++above;
  }
  return static_cast<double>(above) / static_cast<double>(samples.size());
}

friction_profile profile(const grasp& g) {
  using namespace detail;
  friction_profile out;
  const std::array<mpq_class, 3> m = directions(g, out.parameter);
  const mpq_class zero(0);
  const candidate_set set = candidates_of(g, m, &zero);
  critical_value origin;
  origin.polynomial = {0, 1};
  origin.lower = origin.upper = 0;
  origin.rational_value = mpq_class(0);
  origin.mu = mpq_class(0);
  origin.approx = 0;
  // Candidates in (0, inf); 0 itself starts the profile.
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < set.roots.size(); ++k)
    if (!(set.roots[k].rational && set.roots[k].lower == 0)) candidates.push_back(k);
  struct raw_piece {
    const real_root* from;  // null: 0
    mpq_class sample;
    profile_verdicts v;
  };
  std::vector<raw_piece> raw;
  const real_root* previous = nullptr;
  for (std::size_t k = 0; k <= candidates.size(); ++k) {
    const real_root* next = k < candidates.size() ? &set.roots[candidates[k]] : nullptr;
    const mpq_class lam = sample_between(previous, next);
    raw.push_back({previous, lam, verdicts_at(at_parameter(g, out.parameter, lam))});
    previous = next;
  }
  auto value_of = [&](const real_root* r) {
    if (!r) return origin;
    critical_value v = describe(*r);
    add_events(v, *r, set.events, all_events);
    return v;
  };
  out.breakpoints.push_back({origin, std::nullopt});  // mu = 0: no sector, nothing to judge
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (k > 0) {
      critical_value at = value_of(raw[k].from);
      std::optional<profile_verdicts> here;  // judged when mu there is rational
      if (at.mu) here = verdicts_at(at_parameter(g, out.parameter, *at.mu));
      const bool change = !(raw[k].v == raw[k - 1].v) || (here && !(*here == raw[k].v));
      if (!change) continue;  // nothing changes here: merged
      out.breakpoints.push_back({std::move(at), here});
    }
    profile_piece piece;
    piece.from = out.breakpoints.back().at;
    piece.sample = raw[k].sample;
    piece.verdicts = raw[k].v;
    out.pieces.push_back(piece);
  }
  for (std::size_t k = 0; k < out.pieces.size(); ++k)
    out.pieces[k].to = k + 1 < out.breakpoints.size() ? out.breakpoints[k + 1].at : infinite_value();
  return out;
}

}  // namespace concur
