// The exact layer's setup straight from double inputs (planar_data::
// set_up_lazily): the interval frame from the doubles in interval
// arithmetic, the integers left for first use (planar.cpp builds them).
#include "exact/planar.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "exact/planar_internal.hpp"

namespace concur::detail {

using planar_internal::magnitude;
using planar_internal::sector_near_tie;

namespace {

/// 2^e exactly, for e in the normal range [-1022, 1023].
double pow2(long e) {
  assert(e >= -1022 && e <= 1023);
  const std::uint64_t b = static_cast<std::uint64_t>(e + 1023) << 52;
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

/// The binary exponent frexp gives (m = f 2^e, f in [1/2, 1)).
int exponent_of(double m) {
  std::uint64_t b;
  std::memcpy(&b, &m, sizeof b);
  const int biased = static_cast<int>((b >> 52) & 0x7ff);
  if (biased != 0 && biased != 0x7ff) return biased - 1022;
  int e = 0;  // zero, subnormal, inf or NaN
  std::frexp(m, &e);
  return e;
}

/// bits() of the number an interval encloses, when the interval fixes it:
/// zero, or both ends of one sign and one binary exponent.
std::optional<long> interval_bits(const interval& x) {
  if (x.inf() == 0 && x.sup() == 0) return 0;
  if (!(x.inf() > 0 || x.sup() < 0)) return std::nullopt;
  const int lo = exponent_of(std::fabs(x.inf())), hi = exponent_of(std::fabs(x.sup()));
  if (lo != hi) return std::nullopt;
  return lo;
}

/// x as a double when it is one exactly, of binary exponent within +-80 (or
/// zero); `den_exp` is the exponent of its denominator, a power of two.
bool moderate_double(const mpq_class& x, double& out, long& den_exp) {
  const __mpz_struct* num = x.get_num_mpz_t();
  const __mpz_struct* den = x.get_den_mpz_t();
  if (num->_mp_size == 0) {
    out = 0;
    den_exp = 0;
    return true;
  }
#if GMP_NUMB_BITS == 64 && GMP_NAIL_BITS == 0
  if (den->_mp_size == 1 && (num->_mp_size == 1 || num->_mp_size == -1)) {  // one limb each: no GMP calls
    const std::uint64_t n = num->_mp_d[0], d = den->_mp_d[0];
    if ((d & (d - 1)) != 0 || (n >> 53) != 0) return false;  // not a power of two, or more than 53 bits
    den_exp = __builtin_ctzll(d);
    out = static_cast<double>(n) * pow2(-den_exp);  // exact: n < 2^53, den_exp < 64
    if (num->_mp_size < 0) out = -out;
    const int e = exponent_of(out);
    return e >= -80 && e <= 80;
  }
#endif
  const std::size_t db = mpz_sizeinbase(den, 2);
  if (mpz_scan1(den, 0) != db - 1) return false;  // not a power of two
  if (mpz_sizeinbase(num, 2) > 53) return false;
  den_exp = static_cast<long>(db) - 1;
  // Exact: a 53-bit numerator (mpz_get_d is exact below 2^53) over 2^den_exp.
  out = std::ldexp(mpz_get_d(num), static_cast<int>(std::max(-2000L, -den_exp)));
  const int e = exponent_of(out);
  return e >= -80 && e <= 80;
}

using ivec3 = std::array<interval, 3>;
[[gnu::always_inline]] inline ivec3 isub(const ivec3& a, const ivec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
[[gnu::always_inline]] inline interval idot(const ivec3& a, const ivec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
[[gnu::always_inline]] inline ivec3 icross(const ivec3& a, const ivec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
/// An enclosure of x 2^e, |e| <= 2044 (rounding upward: an underflowing bound
/// is rounded outward by the interval product).
interval iscale(const interval& x, long e) {
  assert(e >= -2044 && e <= 2046);
  if (e >= -1022 && e <= 1023) return x * pow2(e);
  const long half = e / 2;
  return (x * pow2(half)) * pow2(e - half);
}

}  // namespace

bool planar_data::set_up_lazily(const planar_input& g, plane_embedding& emb) {
  // Exact doubles of moderate exponent only; L = 2^m clears the positions,
  // 2^mn[i] normal i, 2^qm[i] its mu.
  auto in = std::make_unique<double_inputs>();
  long m = 0;
  std::array<long, 3> mn{}, qm{};
  for (int i = 0; i < 3; ++i) {
    for (int d = 0; d < 3; ++d) {
      long e = 0;
      if (!moderate_double((*g.position[i])[d], in->position[i][d], e)) return false;
      m = std::max(m, e);
      if (!moderate_double((*g.normal[i])[d], in->normal[i][d], e)) return false;
      mn[i] = std::max(mn[i], e);
    }
    if (!moderate_double(*g.mu[i], in->mu[i], qm[i])) return false;
  }

  // The integer setup's data in real terms (r, n, mu the inputs): u = L u_r,
  // K = L^2 K_r, v = L^3 v_r; with 2^iso = L^2 2^iso_r the map gives apexes
  // L^4 M_r(r_i - r_1), M_r(x) = (2^iso_r x.u_r, x.v_r), and directions
  // 2^(qm + 3 mn + 7 m) (N k M_r(n) +- sqrt(num N) M_r(K_r x n)) with
  // N = |n|^2, k = |K_r|^2, c = n.K_r, num = mu^2 (N k - c^2) - c^2.  The
  // interval frame encloses those integers times powers of two, so the
  // integers computed later are its exact frame.
  std::array<interval, 3> num_i, perp_i, c2_i, a2_i;
  std::array<std::array<vec2<interval>, 2>, 3> dir;
  std::array<vec2<interval>, 3> apex;
  interval kk_i, uu_i, vv_i, area_divisor;
  ivec3 u_i, v_i, u_enclosure, v_enclosure;
  long iso_r = 0, a_r = 0;
  std::array<long, 3> g_r{};
  std::array<tie_level, 3> tie{};
  bool ok = true;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    std::array<ivec3, 3> r, n;
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) {
        r[i][d] = interval(in->position[i][d]);
        n[i][d] = interval(in->normal[i][d]);
      }
    u_i = isub(r[1], r[0]);
    const ivec3 k3 = icross(u_i, isub(r[2], r[1]));
    v_i = icross(k3, u_i);
    kk_i = idot(k3, k3);
    uu_i = idot(u_i, u_i);
    vv_i = idot(v_i, v_i);
    if (!(kk_i.inf() > 0)) ok = false;
    iso_r = exponent_of(kk_i.sup()) / 2;
    auto map = [&](const ivec3& x) { return vec2<interval>{iscale(idot(x, u_i), iso_r), idot(x, v_i)}; };
    // M(r1 - r1) = 0 and M(u) = (2^iso |u|^2, 0) exactly (v = K x u is
    // orthogonal to u).
    apex[0] = {interval(0), interval(0)};
    apex[1] = {iscale(uu_i, iso_r), interval(0)};
    apex[2] = map(isub(r[2], r[0]));
    double big = 0;
    for (int i = 1; i < 3; ++i) big = std::max({big, magnitude(apex[i].x), magnitude(apex[i].y)});
    a_r = big > 0 ? exponent_of(big) : 0;
    for (int i = 0; i < 3; ++i) interval_frame_.apex[i] = {iscale(apex[i].x, -a_r), iscale(apex[i].y, -a_r)};
    apex_exponent_ = 4 * m + a_r;
    for (int i = 0; i < 3 && ok; ++i) {
      const interval mu(in->mu[i]);
      const interval c = idot(n[i], k3), nn = idot(n[i], n[i]), nk = nn * kk_i;
      c2_i[i] = c * c;
      // N k - c^2 = |n x K_r|^2 (Lagrange): a sum of squares, without the
      // difference's cancellation when n is nearly along K.
      const ivec3 nxk = icross(n[i], k3);
      perp_i[i] = idot(nxk, nxk);
      if (!(perp_i[i].inf() > 0)) ok = false;  // a normal (nearly) along K: the integer setup decides
      a2_i[i] = mu * mu * perp_i[i];
      num_i[i] = a2_i[i] - c2_i[i];
      if (!(num_i[i].inf() > 0 || num_i[i].sup() < 0)) ok = false;  // tangent or too close to call
      // The near-tie test, decided by the intervals' exponents or left to the integers.
      const std::optional<long> bn = interval_bits(num_i[i]), ba = interval_bits(a2_i[i]), bc = interval_bits(c2_i[i]);
      if (!bn || !ba || !bc) tie_pending_[i] = true;  // the integers decide it, on first use
      else tie[i] = sector_near_tie(*bn, *ba, *bc) ? tie_level::near : tie_level::none;
      if (!ok || num_i[i].sup() < 0) continue;
      // M(n) = (2^iso n.u, n.v) and M(K x n) = (-2^iso n.v, |K|^2 n.u): the
      // triple product (K x n).u = -n.(K x u), and Binet-Cauchy with K.u = 0.
      const interval nu = idot(n[i], u_i), nv = idot(n[i], v_i);
      const vec2<interval> mnv{iscale(nu, iso_r), nv}, mkn{-iscale(nv, iso_r), kk_i * nu};
      const interval& f = nk;
      const interval root = sqrt_upward(num_i[i] * nn);
      const vec2<interval> sv{f * mnv.x, f * mnv.y}, rw{root * mkn.x, root * mkn.y};
      dir[i] = {sv - rw, sv + rw};
      double b = 0;
      for (const auto& dv : dir[i]) b = std::max({b, magnitude(dv.x), magnitude(dv.y)});
      g_r[i] = exponent_of(b);
      for (int sd = 0; sd < 2; ++sd)
        interval_frame_.dir[i][sd] = {iscale(dir[i][sd].x, -g_r[i]), iscale(dir[i][sd].y, -g_r[i])};
      direction_exponent_[i] = qm[i] + 3 * mn[i] + 7 * m + g_r[i];
    }
    // The embedding's enclosures (below), in this scope's upward rounding:
    // L^2 |u|^2 2^iso |K| = 2^(8m + iso_r) |u_r|^2 |K_r| (L = 2^m), and the map.
    area_divisor = uu_i * sqrt_upward(kk_i);
    for (int d = 0; d < 3; ++d) {
      u_enclosure[d] = u_i[d] / uu_i;
      v_enclosure[d] = v_i[d] / vv_i;
    }
  }
  if (!ok) {  // the integer setup overwrites the interval frame and the exponents
    direction_exponent_ = {};
    tie_pending_ = {};
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    sector_exact& se = sectors_[i];
    se.exists = num_i[i].inf() > 0;
    se.tangent = false;
    se.tie = tie[i];
    if (!se.exists) interval_frame_.dir[i] = {};
  }
  iso_ = iso_r + 2 * m;
  // Approximations in the integer setup's terms: u_int / (uu_int L 2^iso) and
  // so on, with the powers of L written out.
  const long double k_mid = midpoint(kk_i);
  // Powers of two in long double (its exponent range holds them and their products).
  const long double p_m = std::ldexp(1.0L, static_cast<int>(-4 * m)), p_iso = std::ldexp(1.0L, static_cast<int>(-iso_r));
  for (int d = 0; d < 3; ++d) {
    emb.origin_[d] = in->position[0][d];
    emb.u_[d] = static_cast<long double>(midpoint(u_i[d])) / midpoint(uu_i) * (p_m * p_iso);
    emb.v_[d] = static_cast<long double>(midpoint(v_i[d])) / midpoint(vv_i) * p_m;
  }
  emb.area_factor_ = 1.0L / (static_cast<long double>(midpoint(uu_i)) * std::sqrt(k_mid)) * (p_m * p_m * p_iso);
  emb.area_divisor_ = {area_divisor.inf(), area_divisor.sup(), 8 * m + iso_r};
  for (int d = 0; d < 3; ++d) {  // the map above, enclosed
    emb.u_enclosure_[d] = {u_enclosure[d].inf(), u_enclosure[d].sup(), -4 * m - iso_r};
    emb.v_enclosure_[d] = {v_enclosure[d].inf(), v_enclosure[d].sup(), -4 * m};
    emb.origin_enclosure_[d] = {in->position[0][d], in->position[0][d]};
  }
  emb.stretch_ = static_cast<double>(std::sqrt(k_mid) * p_iso);
  in->a_r = a_r;
  in->iso_r = iso_r;
  in->g_r = g_r;
  input_ = g;
  doubles_ = std::move(in);
  return true;
}

}  // namespace concur::detail
