// Certificates of the force-closure verdict: a second exact computation in
// the object frame (the cones of admissible internal forces and of
// admissible rigid motions over Q(sqrt D1, sqrt D2, sqrt D3)), rounded to
// rationals and checked exactly (docs/certificates.md).
#include "concur/certificate.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "exact/field.hpp"
#include "exact/predicates.hpp"
#include "exact/pyramid.hpp"

namespace concur {
namespace {

using detail::cross3;
using detail::dot3;
using detail::element;
using zvec = std::array<mpz_class, 3>;
using evec = std::array<element, 3>;
using rows6 = std::array<evec, 6>;

vector_3 sub(const vector_3& a, const vector_3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
vector_3 add(const vector_3& a, const vector_3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
vector_3 times(const rational& s, const vector_3& a) { return {s * a[0], s * a[1], s * a[2]}; }
bool is_zero(const vector_3& a) { return sgn(a[0]) == 0 && sgn(a[1]) == 0 && sgn(a[2]) == 0; }

/// A positive integer multiple of v (its coordinates over their common denominator).
zvec integer_multiple(const vector_3& v) {
  mpz_class l = 1;
  for (const rational& x : v) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x.get_den_mpz_t());
  zvec out;
  for (int d = 0; d < 3; ++d) {
    const mpq_class y = v[d] * l;
    out[d] = y.get_num();  // exact: l clears every denominator
  }
  return out;
}

/// The friction cone of contact i, read from the grasp.
struct cone {
  vector_3 r, n;
  rational mu;
  const std::vector<vector_3>* edges;  // empty: circular
  bool pyramid() const { return !edges->empty(); }
};

cone cone_of(const grasp& g, int i) {
  const contact& c = g[i];
  return {c.position, c.inward_normal, g.friction_coefficient(i), &c.edges};
}

/// Whether f lies strictly inside the cone (circular), exactly.
bool strictly_inside_circular(const cone& k, const vector_3& f) {
  const rational fn = dot3(f, k.n);
  return sgn(fn) > 0 && dot3(f, f) * dot3(k.n, k.n) < (1 + k.mu * k.mu) * fn * fn;
}

/// Whether u lies in the cone's dual {u : u.x >= 0 for every x in the cone}, exactly.
bool in_dual(const cone& k, const vector_3& u) {
  if (k.pyramid()) {
    for (const vector_3& e : *k.edges)
      if (sgn(dot3(u, e)) < 0) return false;
    return true;
  }
  const rational un = dot3(u, k.n);
  return sgn(un) >= 0 && (1 + k.mu * k.mu) * un * un >= k.mu * k.mu * dot3(u, u) * dot3(k.n, k.n);
}

std::string contact_name(int i) { return "contact " + std::to_string(i); }

/// The rigid motion's velocities u_i = v + omega x r_i.
std::array<vector_3, 3> velocities(const grasp& g, const vector_3& v, const vector_3& omega) {
  std::array<vector_3, 3> u;
  for (int i = 0; i < 3; ++i) u[i] = add(v, cross3(omega, g[i].position));
  return u;
}

/// Weights w_j > 0 with f = sum_j w_j e_j, for f strictly inside the pyramid
/// spanned by e (solid and pointed around the normal n): f - t sum_j e_j
/// lies in the pyramid for small t > 0 (t halved from |f| / |c| / 2 until it
/// does, at most 64 times), and then in one triangle (e_0, e_k, e_k+1) of
/// the fan from the first corner of the pyramid's hull (pyramid_hull), so
/// it is a non-negative combination of those three edges (Cramer's rule);
/// adding t to every weight gives the answer.  Exact throughout: at most
/// 3 (f - 2) determinants an attempt for f facets.
std::optional<std::vector<rational>> positive_weights(const std::vector<vector_3>& e, const vector_3& n,
                                                      const vector_3& f) {
  const std::size_t m = e.size();
  const std::vector<std::size_t> hull = detail::pyramid_hull(e, n);
  if (hull.size() < 3) return std::nullopt;
  vector_3 c = {0, 0, 0};
  for (const vector_3& x : e) c = add(c, x);
  rational big_f = 0, big_c = 0;
  for (int d = 0; d < 3; ++d) {
    big_f = std::max(big_f, rational(abs(f[d])));
    big_c = std::max(big_c, rational(abs(c[d])));
  }
  if (sgn(big_c) == 0 || sgn(big_f) == 0) return std::nullopt;
  auto det = [](const vector_3& a, const vector_3& b, const vector_3& x) { return dot3(a, cross3(b, x)); };
  // The three edges' coefficients of h, exactly, if all are >= 0.
  auto weights = [&](const vector_3& h, const rational& t, std::size_t a, std::size_t b,
                     std::size_t q) -> std::optional<std::vector<rational>> {
    const rational d = det(e[a], e[b], e[q]);
    if (sgn(d) == 0) return std::nullopt;
    const rational xa = det(h, e[b], e[q]) / d, xb = det(e[a], h, e[q]) / d, xq = det(e[a], e[b], h) / d;
    if (sgn(xa) < 0 || sgn(xb) < 0 || sgn(xq) < 0) return std::nullopt;
    std::vector<rational> w(m, t);
    w[a] += xa;
    w[b] += xb;
    w[q] += xq;
    return w;
  };
  rational t = big_f / big_c / 2;
  for (int attempt = 0; attempt < 64; ++attempt, t /= 2) {
    const vector_3 h = sub(f, times(t, c));
    // The hull's corners run so that (e_k x e_k+1).x >= 0 inside: a point of
    // the triangle (e_0, e_k, e_k+1) is on that side of each of its sides.
    const vector_3& e0 = e[hull[0]];
    for (std::size_t k = 1; k + 1 < hull.size(); ++k) {
      const vector_3 &a = e[hull[k]], &b = e[hull[k + 1]];
      if (sgn(det(e0, a, h)) < 0 || sgn(det(a, b, h)) < 0 || sgn(det(b, e0, h)) < 0) continue;
      if (auto w = weights(h, t, hull[0], hull[k], hull[k + 1])) return w;
    }
  }
  return std::nullopt;
}

// ---- the second exact computation -------------------------------------------

/// The boundary directions d-, d+ of the three sectors in the object frame,
/// over Q(sqrt D1, sqrt D2, sqrt D3), each scaled by its own positive factor
/// to integers: circular d+- = s +- sqrt(D) w (docs/math.md 2) with D = p/q
/// written sqrt(D) = sqrt(pq)/q; a perfect square pq, and a pyramid's
/// integer boundary, stay rational.
struct directions {
  detail::radicands rad;
  std::array<std::array<evec, 2>, 3> d;
  explicit directions(const std::array<mpz_class, 3>& roots) : rad(roots) {}
};

element constant(const detail::radicands* r, const mpz_class& z) { return element(r, detail::to_exact(z)); }
evec lift(const detail::radicands* r, const zvec& v) {
  return {constant(r, v[0]), constant(r, v[1]), constant(r, v[2])};
}

/// s, w and D's radicand pq (1 for a pyramid or a square) of every sector;
/// all sectors exist.
struct sector_parts {
  zvec s, w;             // d+- = s +- root w, root = sqrt(radicand) (or `rational_root`)
  mpz_class radicand = 1;
  std::optional<mpz_class> rational_root;  // radicand is a square (or a pyramid: d+- given)
  std::array<zvec, 2> boundary;            // pyramid: d-, d+
  bool pyramid = false;
};

sector_parts parts_of(const cone& k, const vector_3& K, const sector_info& info) {
  sector_parts p;
  if (k.pyramid()) {
    p.pyramid = true;
    for (int side = 0; side < 2; ++side) p.boundary[side] = integer_multiple((*info.boundary)[side]);
    return p;
  }
  const rational c = dot3(k.n, K), N = dot3(k.n, k.n), kk = dot3(K, K);
  const vector_3 s = sub(times(kk, k.n), times(c, K));
  const vector_3 w = cross3(K, s);
  const rational D = (k.mu * k.mu * (N * kk - c * c) - c * c) / (N * kk * kk);
  const mpz_class pq = D.get_num() * D.get_den();
  // d+- proportional to q s +- sqrt(pq) w.
  const vector_3 qs = times(rational(D.get_den()), s);
  mpz_class l = 1;
  for (int d = 0; d < 3; ++d) {
    mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), qs[d].get_den_mpz_t());
    mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), w[d].get_den_mpz_t());
  }
  for (int d = 0; d < 3; ++d) {
    p.s[d] = mpq_class(qs[d] * l).get_num();
    p.w[d] = mpq_class(w[d] * l).get_num();
  }
  p.radicand = pq;
  if (mpz_perfect_square_p(pq.get_mpz_t())) p.rational_root = sqrt(pq);
  return p;
}

/// The interior point of the closed cone {x : row . x >= 0 for every row},
/// pointed (the rows have rank 3), as the sum of its candidate extreme rays
/// +-(row_m x row_n) (docs/forces.md); 0 when the cone is {0}.
evec sum_of_extreme_rays(const rows6& rows, const detail::radicands* r) {
  evec sum = {constant(r, 0), constant(r, 0), constant(r, 0)};
  for (int m = 0; m < 6; ++m)
    for (int n = m + 1; n < 6; ++n) {
      const evec c = cross3(rows[m], rows[n]);
      bool nonneg = true, nonpos = true, nonzero = false;
      for (int p = 0; p < 6 && (nonneg || nonpos); ++p) {
        if (p == m || p == n) continue;
        const int s = sign(dot3(rows[p], c));
        nonneg = nonneg && s >= 0;
        nonpos = nonpos && s <= 0;
        nonzero = nonzero || s != 0;
      }
      if (!nonzero || !(nonneg || nonpos)) continue;
      for (int t = 0; t < 3; ++t) sum[t] = nonneg ? sum[t] + c[t] : sum[t] - c[t];
    }
  return sum;
}

bool is_rational(const evec& x) {
  for (const element& e : x)
    if (e.used & ~1u) return false;
  return true;
}

/// x, exactly when it is rational, or its value rounded to `bits` bits.
vector_3 rationalise(const evec& x, long bits) {
  vector_3 out;
  if (is_rational(x)) {
    for (int t = 0; t < 3; ++t) out[t] = static_cast<mpq_class>(x[t].c[0]);
    return out;
  }
  mpfr_t v;
  mpfr_init2(v, bits);
  for (int t = 0; t < 3; ++t) {
    detail::evaluate(v, x[t]);
    mpfr_get_q(out[t].get_mpq_t(), v);
  }
  mpfr_clear(v);
  return out;
}

/// The internal forces of the edge coefficients a (docs/forces.md).
std::array<vector_3, 3> forces_of(const grasp& g, const vector_3& a) {
  const vector_3 e12 = sub(g[1].position, g[0].position), e13 = sub(g[2].position, g[0].position),
                 e23 = sub(g[2].position, g[1].position);
  return {add(times(a[0], e12), times(a[1], e13)), sub(times(a[2], e23), times(a[0], e12)),
          sub(times(-a[1], e13), times(a[2], e23))};
}

/// The positive multiple of the numbers xs (a certificate's, which any
/// positive scale keeps valid) that makes them coprime integers.
void normalise(const std::vector<rational*>& xs) {
  mpz_class l = 1, gcd = 0;
  for (const rational* x : xs) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x->get_den_mpz_t());
  for (const rational* x : xs) {
    const mpq_class y = *x * l;
    mpz_gcd(gcd.get_mpz_t(), gcd.get_mpz_t(), y.get_num_mpz_t());
  }
  if (sgn(gcd) == 0) return;
  const rational scale = rational(l) / rational(gcd);
  for (rational* x : xs) *x *= scale;
}

/// A force-closure certificate from rational edge coefficients a, if it checks.
std::optional<force_closure_certificate> primal(const grasp& g, const vector_3& a) {
  force_closure_certificate c;
  c.kind = certificate_kind::internal_forces;
  c.forces = forces_of(g, a);
  for (int i = 0; i < 3; ++i) {
    const cone k = cone_of(g, i);
    if (!k.pyramid()) continue;
    auto w = positive_weights(*k.edges, k.n, c.forces[i]);
    if (!w) return std::nullopt;
    c.edge_weights[i] = std::move(*w);
  }
  std::vector<rational*> numbers;
  for (int i = 0; i < 3; ++i) {
    for (rational& x : c.forces[i]) numbers.push_back(&x);
    for (rational& x : c.edge_weights[i]) numbers.push_back(&x);
  }
  normalise(numbers);
  if (!check_certificate(g, c).empty()) return std::nullopt;
  return c;
}

/// v and omega of the rigid motion with the velocities u (which must be
/// those of a rigid motion: (u_j - u_i).(r_j - r_i) = 0).
std::pair<vector_3, vector_3> motion_of(const grasp& g, const std::array<vector_3, 3>& u) {
  const vector_3 a = sub(g[1].position, g[0].position), b = sub(g[2].position, g[0].position);
  const vector_3 p = sub(u[1], u[0]), q = sub(u[2], u[0]);
  // omega x a = p gives omega = (a x p) / |a|^2 + alpha a; omega x b = q fixes alpha.
  const rational aa = dot3(a, a);
  const vector_3 base = times(1 / aa, cross3(a, p));
  const vector_3 ab = cross3(a, b);
  const rational alpha = dot3(sub(q, cross3(base, b)), ab) / dot3(ab, ab);
  const vector_3 omega = add(base, times(alpha, a));
  return {sub(u[0], cross3(omega, g[0].position)), omega};
}

/// A not-force-closure certificate from a rational planar rigid motion tau
/// (u_i = tau0 e12 + tau1 K x e12 + tau2 K x R_i in the plane, R_i the
/// integer positions), lifted out of the plane so each u_i + t_i K lies in
/// its cone's dual, if it checks.
std::optional<force_closure_certificate> dual(const grasp& g, const vector_3& tau, const vector_3& K,
                                              const std::array<vector_3, 3>& R) {
  const vector_3 u = sub(R[1], R[0]);
  std::array<vector_3, 3> vel;
  for (int i = 0; i < 3; ++i) {
    const vector_3 lambda = add(add(times(tau[0], u), times(tau[1], cross3(K, u))), times(tau[2], cross3(K, R[i])));
    const cone k = cone_of(g, i);
    rational t = 0;
    if (k.pyramid()) {  // t in [lo, hi]: lambda.e + t K.e >= 0 for every edge
      std::optional<rational> lo, hi;
      for (const vector_3& e : *k.edges) {
        const rational ke = dot3(K, e);
        if (sgn(ke) == 0) continue;
        const rational bound = -dot3(lambda, e) / ke;
        if (sgn(ke) > 0 && (!lo || bound > *lo)) lo = bound;
        if (sgn(ke) < 0 && (!hi || bound < *hi)) hi = bound;
      }
      if (!lo || !hi) return std::nullopt;
      t = (*lo + *hi) / 2;
    } else {  // the top of the concave quadratic (1+mu^2)(u.n)^2 - mu^2 |u|^2 |n|^2 in t
      const rational c = dot3(k.n, K), N = dot3(k.n, k.n), kk = dot3(K, K), mu2 = k.mu * k.mu;
      const rational den = mu2 * N * kk - (1 + mu2) * c * c;
      if (sgn(den) <= 0) return std::nullopt;
      t = (1 + mu2) * c * dot3(lambda, k.n) / den;
    }
    vel[i] = add(lambda, times(t, K));
  }
  force_closure_certificate c;
  c.kind = certificate_kind::rigid_motion;
  std::tie(c.velocity, c.angular_velocity) = motion_of(g, vel);
  normalise({&c.velocity[0], &c.velocity[1], &c.velocity[2], &c.angular_velocity[0], &c.angular_velocity[1],
             &c.angular_velocity[2]});
  if (!check_certificate(g, c).empty()) return std::nullopt;
  return c;
}

/// The rotation about the line through the two contacts other than i, in
/// the sense that keeps contact i's velocity in its cone's dual.
std::optional<force_closure_certificate> missing(const grasp& g, int i) {
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  for (int sense : {1, -1}) {
    force_closure_certificate c;
    c.kind = certificate_kind::rigid_motion;
    c.missing_sector = i;
    c.angular_velocity = times(sense, sub(g[k].position, g[j].position));
    c.velocity = times(-1, cross3(c.angular_velocity, g[j].position));
    normalise({&c.velocity[0], &c.velocity[1], &c.velocity[2], &c.angular_velocity[0], &c.angular_velocity[1],
               &c.angular_velocity[2]});
    if (check_certificate(g, c).empty()) return c;
  }
  return std::nullopt;
}

force_closure_certificate none(std::string reason) {
  force_closure_certificate c;
  c.reason = std::move(reason);
  return c;
}

std::string rational_text(const rational& x) { return "\"" + x.get_str() + "\""; }
std::string vector_text(const vector_3& v) {
  return "[" + rational_text(v[0]) + "," + rational_text(v[1]) + "," + rational_text(v[2]) + "]";
}

}  // namespace

force_closure_certificate certify_force_closure(const grasp& g) { return certify_force_closure(g, judge(g, {false})); }

force_closure_certificate certify_force_closure(const grasp& g, const judge_result& judged) {
  for (int i = 0; i < 3; ++i)
    if (!judged.sectors[i].exists) {
      if (judged.forces.force_closure) throw std::logic_error("certificate: force closure with a missing sector");
      if (auto c = missing(g, i)) return *c;
      throw std::logic_error("certificate: " + contact_name(i) + "'s sector is missing, but no rotation shows it");
    }
  // Integer data: positions R_i (one common positive scale), K, directions.
  std::array<vector_3, 3> r;
  for (int i = 0; i < 3; ++i) r[i] = g[i].position;
  const vector_3 K = detail::contact_plane_normal(r);
  std::array<vector_3, 3> R;
  {
    mpz_class l = 1;
    for (const vector_3& p : r)
      for (const rational& x : p) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x.get_den_mpz_t());
    for (int i = 0; i < 3; ++i) R[i] = times(rational(l), r[i]);
  }
  const zvec k = integer_multiple(K);
  std::array<sector_parts, 3> parts;
  std::array<mpz_class, 3> roots;
  for (int i = 0; i < 3; ++i) {
    parts[i] = parts_of(cone_of(g, i), K, judged.sectors[i]);
    roots[i] = parts[i].rational_root || parts[i].pyramid ? mpz_class(1) : parts[i].radicand;
  }
  directions dirs(roots);
  const detail::radicands* rad = &dirs.rad;
  for (int i = 0; i < 3; ++i) {
    const sector_parts& p = parts[i];
    for (int side = 0; side < 2; ++side) {
      evec& d = dirs.d[i][side];
      if (p.pyramid) {
        d = lift(rad, p.boundary[side]);
        continue;
      }
      const int sign_of_root = side == 0 ? -1 : 1;
      for (int t = 0; t < 3; ++t) {
        if (p.rational_root) {
          d[t] = constant(rad, p.s[t] + sign_of_root * *p.rational_root * p.w[t]);
        } else {
          d[t] = constant(rad, p.s[t]);
          d[t].set(1 << i, detail::to_exact(sign_of_root * p.w[t]));
        }
      }
    }
  }
  const evec kz = lift(rad, k);
  auto integer = [&](const vector_3& v) { return lift(rad, integer_multiple(v)); };
  // Edge vectors of the internal forces over the integer positions: f_i = sum_t a_t E[i][t].
  const evec e12 = integer(sub(R[1], R[0])), e13 = integer(sub(R[2], R[0])), e23 = integer(sub(R[2], R[1]));
  const element zero = constant(rad, 0);
  const evec none3 = {zero, zero, zero};
  auto neg = [&](const evec& v) { return evec{zero - v[0], zero - v[1], zero - v[2]}; };
  const std::array<std::array<evec, 3>, 3> E = {{{e12, e13, none3}, {neg(e12), none3, e23}, {none3, neg(e13), neg(e23)}}};
  // G: cross(d-, f_i) = (K x d-).f_i and cross(f_i, d+) = (d+ x K).f_i, as rows in a.
  rows6 G, H;
  for (int i = 0; i < 3; ++i) {
    const evec lo = cross3(kz, dirs.d[i][0]), hi = cross3(dirs.d[i][1], kz);
    for (int t = 0; t < 3; ++t) {
      G[2 * i][t] = dot3(lo, E[i][t]);
      G[2 * i + 1][t] = dot3(hi, E[i][t]);
    }
  }
  // H: u_i(tau).d_i+- for the planar rigid motions u_i = tau0 e12 + tau1 K x e12 + tau2 K x R_i.
  const evec ku = cross3(kz, e12);
  for (int i = 0; i < 3; ++i) {
    const evec kr = cross3(kz, integer(R[i]));
    for (int side = 0; side < 2; ++side) {
      const evec& d = dirs.d[i][side];
      H[2 * i + side] = {dot3(e12, d), dot3(ku, d), dot3(kr, d)};
    }
  }
  const evec a = sum_of_extreme_rays(G, rad);
  bool closure = true;
  for (const evec& row : G) closure = closure && sign(dot3(row, a)) > 0;
  if (closure != judged.forces.force_closure)
    throw std::logic_error("certificate: the object-frame computation contradicts the force-closure verdict");
  if (!closure) {
    const evec tau = sum_of_extreme_rays(H, rad);
    if (sign(tau[0]) == 0 && sign(tau[1]) == 0 && sign(tau[2]) == 0)
      throw std::logic_error("certificate: not force closure, yet no rigid motion in the duals");
  }
  const evec& x = closure ? a : sum_of_extreme_rays(H, rad);
  const vector_3 kq = {rational(k[0]), rational(k[1]), rational(k[2])};
  const bool exact = is_rational(x);
  for (long bits = 64; bits <= 8192; bits *= 2) {
    const vector_3 q = rationalise(x, bits);
    const auto c = closure ? primal(g, q) : dual(g, q, kq, R);
    if (c) return *c;
    if (exact) break;
  }
  if (closure)
    return none("no rational interior point found at up to 8192 bits (the cones are that thin around it)");
  return none(exact ? "no rational rigid motion checks (unexpected: please report)"
                    : "an exact tie with irrational sector boundaries: the rigid motion that shows it is irrational");
}

std::string check_certificate(const grasp& g, const force_closure_certificate& c) {
  if (c.kind == certificate_kind::none) return "no certificate: " + c.reason;
  if (c.kind == certificate_kind::internal_forces) {
    vector_3 force = {0, 0, 0}, moment = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      force = add(force, c.forces[i]);
      moment = add(moment, cross3(g[i].position, c.forces[i]));
    }
    if (!is_zero(force)) return "the forces do not sum to zero";
    if (!is_zero(moment)) return "the moments do not sum to zero";
    for (int i = 0; i < 3; ++i) {
      const cone k = cone_of(g, i);
      if (!k.pyramid()) {
        if (!strictly_inside_circular(k, c.forces[i])) return contact_name(i) + ": the force is not strictly inside the cone";
        continue;
      }
      const std::vector<rational>& w = c.edge_weights[i];
      if (w.size() != k.edges->size()) return contact_name(i) + ": one weight per pyramid edge expected";
      vector_3 sum = {0, 0, 0};
      for (std::size_t j = 0; j < w.size(); ++j) {
        if (sgn(w[j]) <= 0) return contact_name(i) + ": a weight is not positive";
        sum = add(sum, times(w[j], (*k.edges)[j]));
      }
      if (!is_zero(sub(sum, c.forces[i]))) return contact_name(i) + ": the weights do not give the force";
    }
    return "";
  }
  const std::array<vector_3, 3> u = velocities(g, c.velocity, c.angular_velocity);
  if (is_zero(u[0]) && is_zero(u[1]) && is_zero(u[2])) return "the rigid motion is zero at every contact";
  for (int i = 0; i < 3; ++i)
    if (!in_dual(cone_of(g, i), u[i])) return contact_name(i) + ": the velocity is not in the cone's dual";
  return "";
}

std::string certificate_json(const force_closure_certificate& c) {
  std::string out = "{\"kind\":";
  switch (c.kind) {
    case certificate_kind::internal_forces: {
      out += "\"internal_forces\",\"forces\":[";
      for (int i = 0; i < 3; ++i) out += (i ? "," : "") + vector_text(c.forces[i]);
      out += "],\"edge_weights\":[";
      for (int i = 0; i < 3; ++i) {
        if (i) out += ',';
        if (c.edge_weights[i].empty()) {
          out += "null";
          continue;
        }
        out += '[';
        for (std::size_t j = 0; j < c.edge_weights[i].size(); ++j) out += (j ? "," : "") + rational_text(c.edge_weights[i][j]);
        out += ']';
      }
      out += "]}";
      return out;
    }
    case certificate_kind::rigid_motion:
      out += "\"rigid_motion\",\"velocity\":" + vector_text(c.velocity) +
             ",\"angular_velocity\":" + vector_text(c.angular_velocity) + ",\"missing_sector\":" +
             (c.missing_sector ? std::to_string(*c.missing_sector) : std::string("null")) + "}";
      return out;
    case certificate_kind::none:
      break;
  }
  out += "\"none\",\"reason\":\"" + c.reason + "\"}";
  return out;
}

}  // namespace concur
