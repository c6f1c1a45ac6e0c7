#include "exact/prepared.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace concur::detail {
namespace {

using v3 = vector_3;

v3 sub(const v3& a, const v3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
v3 scale(const rational& k, const v3& a) { return {k * a[0], k * a[1], k * a[2]}; }
rational dot3(const v3& a, const v3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
v3 cross3(const v3& a, const v3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Double approximation of a rational (nearest; saturates to inf or 0).
double approx(const rational& q) {
  mpfr_t x;
  mpfr_init2(x, 53);
  mpfr_set_q(x, q.get_mpq_t(), MPFR_RNDN);
  const double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  return d;
}

/// Multiplies every rational by the lcm of their denominators and divides by
/// the gcd of the numerators: a positive rescaling to coprime integers.
template <std::size_t N>
std::array<mpz_class, N> to_integers(const std::array<rational, N>& q, rational* factor = nullptr) {
  mpz_class l = 1, g = 0;
  for (const auto& x : q) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x.get_den_mpz_t());
  std::array<mpz_class, N> z;
  for (std::size_t i = 0; i < N; ++i) {
    z[i] = q[i].get_num() * (l / q[i].get_den());
    mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), z[i].get_mpz_t());
  }
  if (g > 1)
    for (auto& x : z) mpz_divexact(x.get_mpz_t(), x.get_mpz_t(), g.get_mpz_t());
  if (factor) *factor = rational(l, g == 0 ? mpz_class(1) : g);
  return z;
}

long bits(const mpz_class& z) { return sgn(z) == 0 ? 0 : static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)); }

interval make_interval(const std::pair<double, double>& e) { return interval(e.first, e.second); }

}  // namespace

prepared::prepared(const grasp& g) {
  const v3& r1 = g[0].position;
  origin_ = r1;
  const v3 k = cross3(sub(g[1].position, r1), sub(g[2].position, g[1].position));
  u_ = sub(g[1].position, r1);
  v_ = cross3(k, u_);
  uu_ = dot3(u_, u_);
  vv_ = dot3(v_, v_);
  const rational kk = dot3(k, k);
  auto map = [&](const v3& x) { return std::array<rational, 2>{dot3(x, u_), dot3(x, v_)}; };

  // Apexes: M(r_i - r1), all three cleared together.
  std::array<rational, 6> ap;
  for (int i = 0; i < 3; ++i) {
    auto m = map(sub(g[i].position, r1));
    ap[2 * i] = m[0];
    ap[2 * i + 1] = m[1];
  }
  const auto api = to_integers(ap, &apex_scale_);
  for (int i = 0; i < 3; ++i) apex_[i] = {api[2 * i], api[2 * i + 1]};
  for (int d = 0; d < 3; ++d) {
    origin_d_[d] = approx(r1[d]);
    u_d_[d] = approx(u_[d] / (apex_scale_ * uu_));
    v_d_[d] = approx(v_[d] / (apex_scale_ * vv_));
  }
  // frame area = scale^2 |u|^2 |v|^2 * (object area) / (|u| |v|), and |v| = |K| |u|.
  area_factor_ = 1.0 / (approx(apex_scale_ * apex_scale_ * uu_) * std::sqrt(approx(kk)));

  std::array<mpz_class, 3> radicand;
  for (int i = 0; i < 3; ++i) {
    sector_exact& se = sectors_[i];
    const v3& n = g[i].inward_normal;
    const rational& mu = g.friction_coefficient(i);
    const rational c = dot3(n, k), nn = dot3(n, n);
    const rational perp = nn * kk - c * c;  // |K|^2 |n_proj|^2 >= 0; 0 iff s = 0
    se.tan2_delta = sgn(perp) == 0 ? HUGE_VAL : approx(c * c / perp);
    radicand[i] = 0;
    if (sgn(perp) == 0) continue;  // normal along K: the plane meets the cone at the apex only
    // D = (mu^2 (|n|^2|K|^2 - c^2) - c^2) / (|n|^2 |K|^4): the spec's D_i, simplified
    // with s . n = |K|^2 |n_proj|^2, |s|^2 = |K|^4 |n_proj|^2, |w|^2 = |K|^2 |s|^2.
    rational dq = (mu * mu * perp - c * c) / (nn * kk * kk);
    dq.canonicalize();
    const int sd = sgn(dq);
    se.tangent = sd == 0;
    se.exists = sd > 0;
    se.tan2_half_angle = approx(dq * kk);
    if (!se.exists) continue;
    const v3 s = sub(scale(kk, n), scale(c, k));
    const v3 w = cross3(k, s);
    // sqrt(p/q) = sqrt(p q) / q: direction * q = q S +/- sqrt(p q) W.
    const auto ms = map(s), mw = map(w);
    const rational q(dq.get_den());
    auto sw = to_integers(std::array<rational, 4>{q * ms[0], q * ms[1], mw[0], mw[1]});
    mpz_class d = dq.get_num() * dq.get_den();
    while (mpz_divisible_ui_p(d.get_mpz_t(), 4)) {  // sqrt(4 d) W = sqrt(d) (2 W)
      d /= 4;
      sw[2] *= 2;
      sw[3] *= 2;
    }
    se.s = {sw[0], sw[1]};
    se.w = {sw[2], sw[3]};
    se.d = d;
    radicand[i] = d;
  }

  // Interval frame: the same data, each group scaled by a power of two so
  // that the enclosures stay in range (a positive scale changes no sign).
  long ab = 0;
  for (const auto& a : apex_) ab = std::max({ab, bits(a[0]), bits(a[1])});
  apex_exponent_ = ab;
  for (int i = 0; i < 3; ++i)
    interval_frame_.apex[i] = {make_interval(enclose(apex_[i][0], -ab)), make_interval(enclose(apex_[i][1], -ab))};
  std::array<std::array<std::pair<double, double>, 5>, 3> e{};  // S, W, D enclosures
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = sectors_[i];
    if (!se.exists) continue;
    const long h = bits(se.d) / 2;  // D 2^-2h ~ 1, W 2^h
    const long gb = std::max({bits(se.s[0]), bits(se.s[1]), bits(se.w[0]) + h, bits(se.w[1]) + h});
    direction_exponent_[i] = gb;
    e[i] = {enclose(se.s[0], -gb), enclose(se.s[1], -gb), enclose(se.w[0], h - gb), enclose(se.w[1], h - gb),
            enclose(se.d, -2 * h)};
  }
  CGAL::Protect_FPU_rounding<true> guard;
  for (int i = 0; i < 3; ++i) {
    if (!sectors_[i].exists) {
      interval_frame_.dir[i] = {};
      continue;
    }
    const interval root = CGAL::sqrt(interval(std::max(0.0, e[i][4].first), e[i][4].second));
    const vec2<interval> s{make_interval(e[i][0]), make_interval(e[i][1])};
    const vec2<interval> rw{root * make_interval(e[i][2]), root * make_interval(e[i][3])};
    interval_frame_.dir[i][minus] = s - rw;
    interval_frame_.dir[i][plus] = s + rw;
  }
}

const frame<element>& prepared::exact_frame() const {
  if (!exact_) {
    std::array<mpz_class, 3> d = {sectors_[0].d, sectors_[1].d, sectors_[2].d};
    exact_ = std::make_unique<exact_state>(d);
    const radicands* r = &exact_->rad;
    frame<element>& fr = exact_->fr;
    for (int i = 0; i < 3; ++i) {
      fr.apex[i] = {element(r, to_exact(apex_[i][0])), element(r, to_exact(apex_[i][1]))};
      for (int sd = 0; sd < 2; ++sd) {
        vec2<element>& dir = fr.dir[i][sd];
        dir.x = element(r, to_exact(sectors_[i].s[0]));
        dir.y = element(r, to_exact(sectors_[i].s[1]));
        if (!sectors_[i].exists) continue;
        const mpz_class wx = sd == plus ? sectors_[i].w[0] : mpz_class(-sectors_[i].w[0]);
        const mpz_class wy = sd == plus ? sectors_[i].w[1] : mpz_class(-sectors_[i].w[1]);
        dir.x.set(1 << i, to_exact(wx));
        dir.y.set(1 << i, to_exact(wy));
      }
    }
  }
  return exact_->fr;
}

std::array<double, 3> prepared::approx_3d(double x, double y) const {
  return {origin_d_[0] + x * u_d_[0] + y * v_d_[0], origin_d_[1] + x * u_d_[1] + y * v_d_[1],
          origin_d_[2] + x * u_d_[2] + y * v_d_[2]};
}

vector_3 prepared::to_3d(const rational& x, const rational& y) const {
  // Apex coordinates are apex_scale * M(p - r1), and p - r1 = a u + b v with
  // a = M_x / |u|^2, b = M_y / |v|^2 since u and v are orthogonal.
  const rational a = x / (apex_scale_ * uu_), b = y / (apex_scale_ * vv_);
  vector_3 p;
  for (int d = 0; d < 3; ++d) p[d] = origin_[d] + a * u_[d] + b * v_[d];
  return p;
}

}  // namespace concur::detail
