// The exact layer's setup: a grasp's numbers to integer planar data and the
// interval frame enclosing them, and the embedding back; the integers of a
// grasp first set up from doubles (planar_lazy.cpp), on first use.
#include "exact/planar.hpp"

#include "exact/dw_frame.hpp"
#include "exact/planar_internal.hpp"
#include "exact/rounding.hpp"
#include "exact/pyramid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

namespace concur::detail {

using planar_internal::magnitude;
using planar_internal::sector_near_tie;

namespace {

using z3 = std::array<mpz_class, 3>;

/// Approximation of z / d (saturates to inf or 0), from the leading 53 bits
/// of each: an approximation only, never a decision.
long double approx_ld(const mpz_class& z, const mpz_class& d = 1) {
  if (sgn(z) == 0) return 0.0L;
  long ez = 0, ed = 0;
  const long double mz = mpz_get_d_2exp(&ez, z.get_mpz_t()), md = mpz_get_d_2exp(&ed, d.get_mpz_t());
  const long k = ez - ed;
  if (k > 20000) return (mz / md > 0 ? 1 : -1) * HUGE_VALL;
  return std::ldexp(mz / md, static_cast<int>(std::max(k, -20000L)));
}

/// z / d (d > 0) enclosed as [lo, hi] 2^exponent: mpz_get_d_2exp truncates
/// towards zero, so each mantissa lies between it and the next double away
/// from zero.
plane_embedding::interval_power enclose_ratio(const mpz_class& z, const mpz_class& d) {
  if (sgn(z) == 0) return {0, 0, 0};
  long ez = 0, ed = 0;
  const double mz = mpz_get_d_2exp(&ez, z.get_mpz_t()), md = mpz_get_d_2exp(&ed, d.get_mpz_t());
  CGAL::Protect_FPU_rounding<true> guard;
  const interval zi = mz > 0 ? interval(mz, std::nextafter(mz, HUGE_VAL)) : interval(std::nextafter(mz, -HUGE_VAL), mz);
  const interval q = zi / interval(md, std::nextafter(md, HUGE_VAL));
  return {q.inf(), q.sup(), ez - ed};
}

/// A rational's enclosure by two doubles (unbounded beyond binary64's
/// normal range).
std::array<double, 2> enclose_rational(const mpq_class& x) {
  if (sgn(x) == 0) return {0, 0};
  const double d = x.get_d();  // truncated towards zero
  if (!std::isfinite(d) || std::fabs(d) < 0x1p-1000 || std::fabs(d) > 0x1p1000) return {-HUGE_VAL, HUGE_VAL};
  if (mpq_class(d) == x) return {d, d};
  return d > 0 ? std::array<double, 2>{d, std::nextafter(d, HUGE_VAL)} : std::array<double, 2>{std::nextafter(d, -HUGE_VAL), d};
}

long bits(const mpz_class& z) { return sgn(z) == 0 ? 0 : static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)); }

interval make_interval(const std::pair<double, double>& e) { return interval(e.first, e.second); }

}  // namespace

planar_data::planar_data(const planar_input& in, bool from_doubles, plane_embedding& embedding) {
  if (!from_doubles || in.has_pyramid() || !set_up_lazily(in, embedding)) integers(in, &embedding);
}

namespace {

/// integers()'s temporaries, one set per thread: their limbs are reused from
/// one grasp to the next instead of allocated for each.
struct setup_scratch {
  std::array<z3, 3> r;
  z3 u, k, v, t, n;
  mpz_class scale, l, kk, uu, vv, c, nn, perp, a2, b2, num, nu, nv, f, tmp;
};
setup_scratch& scratch() {
  thread_local setup_scratch s;
  return s;
}
// Straight GMP calls into existing integers, no expression temporaries.
void sub_into(z3& r, const z3& a, const z3& b) {
  for (int d = 0; d < 3; ++d) mpz_sub(r[d].get_mpz_t(), a[d].get_mpz_t(), b[d].get_mpz_t());
}
void dot_into(mpz_class& r, const z3& a, const z3& b) {
  mpz_mul(r.get_mpz_t(), a[0].get_mpz_t(), b[0].get_mpz_t());
  mpz_addmul(r.get_mpz_t(), a[1].get_mpz_t(), b[1].get_mpz_t());
  mpz_addmul(r.get_mpz_t(), a[2].get_mpz_t(), b[2].get_mpz_t());
}
void cross_into(z3& r, const z3& a, const z3& b) {  // r is neither a nor b
  for (int d = 0; d < 3; ++d) {
    const int p = (d + 1) % 3, q = (d + 2) % 3;  // r_d = a_p b_q - a_q b_p
    mpz_mul(r[d].get_mpz_t(), a[p].get_mpz_t(), b[q].get_mpz_t());
    mpz_submul(r[d].get_mpz_t(), a[q].get_mpz_t(), b[p].get_mpz_t());
  }
}
/// Positions R_i = L r_i (one positive scale L for all: the lcm of their
/// denominators) into sc.scale and sc.r, u = R_2 - R_1 and K = u x (R_3 -
/// R_2) into sc.u and sc.k (sc.t holds R_3 - R_2).
void integer_positions(const planar_input& g, setup_scratch& sc) {
  mpz_set_ui(sc.scale.get_mpz_t(), 1);
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d)
      mpz_lcm(sc.scale.get_mpz_t(), sc.scale.get_mpz_t(), (*g.position[i])[d].get_den_mpz_t());
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      mpz_ptr x = sc.r[i][d].get_mpz_t();
      mpz_divexact(x, sc.scale.get_mpz_t(), (*g.position[i])[d].get_den_mpz_t());
      mpz_mul(x, x, (*g.position[i])[d].get_num_mpz_t());
    }
  sub_into(sc.u, sc.r[1], sc.r[0]);
  sub_into(sc.t, sc.r[2], sc.r[1]);
  cross_into(sc.k, sc.u, sc.t);
}
/// z = l x / den(x) num(x) for l = lcm of the denominators (integers
/// proportional to the rationals by the positive factor l).
void clear_into(z3& z, mpz_class& l, const std::array<mpq_class, 3>& x) {
  mpz_set(l.get_mpz_t(), x[0].get_den_mpz_t());
  for (int d = 1; d < 3; ++d) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x[d].get_den_mpz_t());
  for (int d = 0; d < 3; ++d) {
    mpz_divexact(z[d].get_mpz_t(), l.get_mpz_t(), x[d].get_den_mpz_t());
    mpz_mul(z[d].get_mpz_t(), z[d].get_mpz_t(), x[d].get_num_mpz_t());
  }
}

/// Contact i's integers from its normal n (cleared into sc.n), with sc.k and
/// sc.kk already set: c = n.K, N = |n|^2 and perp = N k - c^2 (>= 0; 0
/// exactly when s = 0).
void contact_integers(const planar_input& g, int i, setup_scratch& sc) {
  clear_into(sc.n, sc.l, *g.normal[i]);
  dot_into(sc.c, sc.n, sc.k);
  dot_into(sc.nn, sc.n, sc.n);
  mpz_mul(sc.perp.get_mpz_t(), sc.nn.get_mpz_t(), sc.kk.get_mpz_t());
  mpz_submul(sc.perp.get_mpz_t(), sc.c.get_mpz_t(), sc.c.get_mpz_t());
}
/// From contact_integers' values and mu = p / q: a2 = p^2 perp, b2 = (q c)^2
/// and num = a2 - b2 (D_spec = num / (q^2 N k^2)).
void sector_numerator(const mpq_class& mu, setup_scratch& sc) {
  mpz_mul(sc.a2.get_mpz_t(), mu.get_num_mpz_t(), mu.get_num_mpz_t());
  mpz_mul(sc.a2.get_mpz_t(), sc.a2.get_mpz_t(), sc.perp.get_mpz_t());
  mpz_mul(sc.b2.get_mpz_t(), mu.get_den_mpz_t(), sc.c.get_mpz_t());
  mpz_mul(sc.b2.get_mpz_t(), sc.b2.get_mpz_t(), sc.b2.get_mpz_t());
  mpz_sub(sc.num.get_mpz_t(), sc.a2.get_mpz_t(), sc.b2.get_mpz_t());
}
/// The angles' tangents as balls from contact_integers' (and, with `psi`,
/// sector_numerator's) integers: tan^2 delta = c^2 / perp and tan^2 psi =
/// num / (q^2 N k) (angle_integers_of's, within a few 2^-104).
void angle_balls(setup_scratch& sc, const mpz_class& q, bool psi, sector_exact& se) {
  const nearest_rounding nearest;  // the balls' algorithms need it
  se.angle_balls = true;
  const scaled_ball c = ball_of(sc.c, sc.tmp), perp = ball_of(sc.perp, sc.tmp);
  se.tan2_delta = c * c / perp;
  if (!psi) return;
  const scaled_ball num = ball_of(sc.num, sc.tmp), qb = ball_of(q, sc.tmp), nn = ball_of(sc.nn, sc.tmp),
                    kk = ball_of(sc.kk, sc.tmp);
  se.tan2_psi = num / (qb * qb * nn * kk);
}

}  // namespace

void planar_data::build_integers() const { integers(input_, nullptr); }

std::array<angle_integers, 3> angle_integers_of(const planar_input& g) {
  setup_scratch& sc = scratch();
  integer_positions(g, sc);
  dot_into(sc.kk, sc.k, sc.k);
  std::array<angle_integers, 3> out;
  for (int i = 0; i < 3; ++i) {
    contact_integers(g, i, sc);
    sector_numerator(*g.mu[i], sc);
    angle_integers& a = out[static_cast<std::size_t>(i)];
    const mpz_class& q = g.mu[i]->get_den();
    mpz_mul(a.c2.get_mpz_t(), sc.c.get_mpz_t(), sc.c.get_mpz_t());
    a.perp = sc.perp;
    a.num = sc.num;
    mpz_mul(a.den.get_mpz_t(), q.get_mpz_t(), q.get_mpz_t());
    mpz_mul(a.den.get_mpz_t(), a.den.get_mpz_t(), sc.nn.get_mpz_t());
    mpz_mul(a.den.get_mpz_t(), a.den.get_mpz_t(), sc.kk.get_mpz_t());
  }
  return out;
}

namespace {
/// v = K x u and |K|^2, |u|^2, |v|^2 into the scratch (after integer_positions).
void axes_into(setup_scratch& sc) {
  cross_into(sc.v, sc.k, sc.u);
  dot_into(sc.kk, sc.k, sc.k);
  dot_into(sc.uu, sc.u, sc.u);
  dot_into(sc.vv, sc.v, sc.v);
}
/// The axes the scratch holds after axes_into.
integer_axes axes_in(const setup_scratch& sc) {
  integer_axes a;
  a.l = sc.scale;
  a.u = sc.u;
  a.v = sc.v;
  a.kk = sc.kk;
  a.uu = sc.uu;
  a.vv = sc.vv;
  return a;
}
}  // namespace

integer_axes integer_axes_of(const planar_input& in) {
  setup_scratch& sc = scratch();
  integer_positions(in, sc);
  axes_into(sc);
  return axes_in(sc);
}

const integer_axes& planar_data::axes() const {
  if (!axes_) axes_ = integer_axes_of(input_);
  return *axes_;
}

void planar_data::integers(const planar_input& g, plane_embedding* emb) const {
  const bool full = emb != nullptr;
  setup_scratch& sc = scratch();
  integer_positions(g, sc);
  axes_into(sc);
  if (!axes_) axes_ = axes_in(sc);  // kept for axes()
  const mpz_class& scale = sc.scale;
  std::array<z3, 3>& r = sc.r;
  const z3 &u = sc.u, &k = sc.k, &v = sc.v;
  const mpz_class &kk = sc.kk, &uu = sc.uu, &vv = sc.vv;
  // |v| = |K| |u|: scale the first axis by 2^iso ~ |K| so that both coordinates
  // have the same magnitude (a positive diagonal map: no sign changes), or the
  // intervals of the second would swamp the first.
  // (The double setup chose iso_ already, consistently with its interval frame.)
  const long iso = full ? bits(kk) / 2 : iso_;
  assert(iso >= 0);
  const auto iso_bits = static_cast<mp_bitcnt_t>(iso);
  auto& self = const_cast<planar_data&>(*this);  // full runs from the constructor only
  if (full) {
    self.iso_ = iso;
    long e = 0;
    const double m = mpz_get_d_2exp(&e, kk.get_mpz_t());  // kk = m 2^e, e - 2 iso in {0, 1}
    emb->stretch_ = std::sqrt(std::ldexp(m, static_cast<int>(e - 2 * iso)));
  }
  // M(x) = (2^iso x.u, x.v) of r_i - r_1.
  for (int i = 0; i < 3; ++i) {
    sub_into(sc.t, r[i], r[0]);
    dot_into(apex_[i][0], sc.t, u);
    mpz_mul_2exp(apex_[i][0].get_mpz_t(), apex_[i][0].get_mpz_t(), iso_bits);
    dot_into(apex_[i][1], sc.t, v);
  }
  mpz_class& tmp = sc.tmp;
  if (full) {
    mpz_class &u_den = tmp, &v_den = sc.f;
    mpz_mul(u_den.get_mpz_t(), uu.get_mpz_t(), scale.get_mpz_t());
    mpz_mul_2exp(u_den.get_mpz_t(), u_den.get_mpz_t(), iso_bits);  // |u|^2 L 2^iso
    mpz_mul(v_den.get_mpz_t(), vv.get_mpz_t(), scale.get_mpz_t());  // |v|^2 L
    for (int d = 0; d < 3; ++d) {
      emb->origin_[d] = static_cast<long double>((*g.position[0])[d].get_d());
      emb->u_[d] = approx_ld(u[d], u_den);
      emb->v_[d] = approx_ld(v[d], v_den);
      emb->u_enclosure_[d] = enclose_ratio(u[d], u_den);
      emb->v_enclosure_[d] = enclose_ratio(v[d], v_den);
      emb->origin_enclosure_[d] = enclose_rational((*g.position[0])[d]);
    }
    // frame area = |u|^2 |v|^2 (alpha, beta)-area, integer-space area = |u| |v|
    // (alpha, beta)-area, object area = integer-space area / L^2, |v| = |K| |u|:
    // an approximation only.
    mpz_mul(tmp.get_mpz_t(), scale.get_mpz_t(), scale.get_mpz_t());
    mpz_mul(tmp.get_mpz_t(), tmp.get_mpz_t(), uu.get_mpz_t());
    mpz_mul_2exp(tmp.get_mpz_t(), tmp.get_mpz_t(), iso_bits);
    emb->area_factor_ = 1.0L / (approx_ld(tmp) * std::sqrt(approx_ld(kk)));
    {  // tmp |K| enclosed: mpz_get_d_2exp truncates, so each mantissa lies in [m, next(m)]
      long e1 = 0, e2 = 0;
      const double m1 = mpz_get_d_2exp(&e1, tmp.get_mpz_t());
      const double m2 = mpz_get_d_2exp(&e2, kk.get_mpz_t());
      CGAL::Protect_FPU_rounding<true> guard;
      interval k2(m2, std::nextafter(m2, HUGE_VAL));
      if (e2 % 2 != 0) {  // an even exponent for the square root (doubling is exact)
        k2 = k2 * interval(2);
        --e2;
      }
      const interval x = interval(m1, std::nextafter(m1, HUGE_VAL)) * sqrt_upward(k2);
      emb->area_divisor_ = {x.inf(), x.sup(), e1 + e2 / 2};
    }
  }

  for (int i = 0; i < 3; ++i) {
    sector_exact& se = sectors_[i];
    const z3& n = sc.n;
    contact_integers(g, i, sc);  // c, N, perp = |K|^2 |n_proj|^2 |n|-scaled
    const mpq_class& mu = *g.mu[i];
    const mpz_class& q = mu.get_den();
    const mpz_class &nn = sc.nn, &perp = sc.perp;
    if (g.edges[i]) {  // the pyramid model: the wedge, and the circular cone's angle beside it
      assert(full);    // a pyramid never takes the double setup
      sector_numerator(mu, sc);
      se.cone_sector = sgn(perp) > 0 && sgn(sc.num) > 0;
      angle_balls(sc, q, se.cone_sector, se);
      pyramid_sector(*g.edges[i], k, kk, u, v, iso, se);
      continue;
    }
    if (sgn(perp) == 0) {  // normal along K: the plane meets the cone at the apex only
      if (full) angle_balls(sc, q, false, se);
      continue;
    }
    // D_spec = (mu^2 (N k - c^2) - c^2) / (N k^2) = num / (q^2 N k^2).
    sector_numerator(mu, sc);
    const mpz_class &a2 = sc.a2, &b2 = sc.b2, &num = sc.num;
    const int sd = sgn(num);
    if (full) {
      se.tangent = sd == 0;
      se.tie = sd == 0                                             ? tie_level::exact
               : sector_near_tie(bits(num), bits(a2), bits(b2)) ? tie_level::near
                                                                 : tie_level::none;
      se.exists = sd > 0;
      angle_balls(sc, q, se.exists, se);
    } else if (tie_pending_[i]) {  // the double setup's exponents left it open
      se.tie = sector_near_tie(bits(num), bits(a2), bits(b2)) ? tie_level::near : tie_level::none;
      tie_pending_[i] = false;
    }
    assert(se.exists == (sd > 0) && se.tangent == (sd == 0));  // the double setup's intervals decided alike
    if (!se.exists && !se.tangent) continue;
    mpz_class &nu = sc.nu, &nv = sc.nv, &f = sc.f;
    dot_into(nu, n, u);
    dot_into(nv, n, v);
    mpz_mul(f.get_mpz_t(), q.get_mpz_t(), nn.get_mpz_t());
    mpz_mul(f.get_mpz_t(), f.get_mpz_t(), kk.get_mpz_t());  // q N k
    // s = f M(n), M(n) = (2^iso n.u, n.v): a tangent plane touches the cone along s.
    mpz_mul(se.s[0].get_mpz_t(), f.get_mpz_t(), nu.get_mpz_t());
    mpz_mul_2exp(se.s[0].get_mpz_t(), se.s[0].get_mpz_t(), iso_bits);
    mpz_mul(se.s[1].get_mpz_t(), f.get_mpz_t(), nv.get_mpz_t());
    if (!se.exists) continue;
    // M(K x n) = (-2^iso n.v, |K|^2 n.u): (K x n).u = -n.(K x u), and
    // (K x n).(K x u) = |K|^2 n.u - (K.u)(n.K) with K.u = 0.
    mpz_mul_2exp(se.w[0].get_mpz_t(), nv.get_mpz_t(), iso_bits);
    mpz_neg(se.w[0].get_mpz_t(), se.w[0].get_mpz_t());
    mpz_mul(se.w[1].get_mpz_t(), kk.get_mpz_t(), nu.get_mpz_t());
    mpz_mul(se.d.get_mpz_t(), num.get_mpz_t(), nn.get_mpz_t());
    // sqrt(4^t d) W = sqrt(d) (2^t W): keep the radicand small.
    const unsigned long t = mpz_scan1(se.d.get_mpz_t(), 0) / 2;
    if (t > 0) {
      se.d >>= 2 * t;
      se.w[0] <<= t;
      se.w[1] <<= t;
    }
    // A perfect square (e.g. normals in the plane with rational mu): the
    // directions are rational; fold the root into W and keep D = 1, which the
    // exact frame turns into constant directions.
    if (mpz_perfect_square_p(se.d.get_mpz_t())) {
      mpz_class root;
      mpz_sqrt(root.get_mpz_t(), se.d.get_mpz_t());
      se.w[0] *= root;
      se.w[1] *= root;
      se.d = 1;
    }
  }

  rational_ = all_sectors_exist() && sectors_[0].d == 1 && sectors_[1].d == 1 && sectors_[2].d == 1;
  if (!full) {  // the interval frame and the direction exponents are the double setup's
    for (int i = 0; i < 3; ++i)
      if (sectors_[i].exists) radicand_exponent_[i] = bits(sectors_[i].d) / 2;
    integers_ready_ = true;
    return;
  }

  // Interval frame: the same data, each group scaled by a power of two so
  // that the enclosures stay in range (a positive scale changes no sign).
  long ab = 0;
  for (const auto& a : apex_) ab = std::max({ab, bits(a[0]), bits(a[1])});
  self.apex_exponent_ = ab;
  for (int i = 0; i < 3; ++i)
    self.interval_frame_.apex[i] = {make_interval(enclose(apex_[i][0], -ab)), make_interval(enclose(apex_[i][1], -ab))};
  std::array<std::array<std::pair<double, double>, 5>, 3> e{};  // S, W, D enclosures
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = sectors_[i];
    if (!se.exists) continue;
    const long h = bits(se.d) / 2;  // D 2^-2h ~ 1, W 2^h
    const long gb = std::max({bits(se.s[0]), bits(se.s[1]), bits(se.w[0]) + h, bits(se.w[1]) + h});
    self.direction_exponent_[i] = gb;
    radicand_exponent_[i] = h;
    e[i] = {enclose(se.s[0], -gb), enclose(se.s[1], -gb), enclose(se.w[0], h - gb), enclose(se.w[1], h - gb),
            enclose(se.d, -2 * h)};
  }
  CGAL::Protect_FPU_rounding<true> guard;
  for (int i = 0; i < 3; ++i) {
    if (!sectors_[i].exists) {
      self.interval_frame_.dir[i] = {};
      continue;
    }
    const interval root = sqrt_upward(interval(std::max(0.0, e[i][4].first), e[i][4].second));
    const vec2<interval> s{make_interval(e[i][0]), make_interval(e[i][1])};
    const vec2<interval> rw{root * make_interval(e[i][2]), root * make_interval(e[i][3])};
    self.interval_frame_.dir[i][minus] = s - rw;
    self.interval_frame_.dir[i][plus] = s + rw;
  }
  integers_ready_ = true;
}

}  // namespace concur::detail
