// A grasp's frame and its map back to the object frame in double-word balls
// (dw_frame.hpp): the printed approximations' second stage.
#include "exact/dw_frame.hpp"

#include <gmpxx.h>

#include <cstdint>
#include <cstdlib>
#include <memory>

#include "exact/planar.hpp"
#include "exact/rounding.hpp"

namespace concur::detail {

namespace {

/// x 2^e, or `ok` cleared when |e| is beyond the balls' powers of two.
dw_ball scaled(const dw_ball& x, long e, bool& ok) {
  if (x.exact_zero()) return {};  // 0 at any scale (C1's apex is always 0: the frame's scale does not matter)
  if (e > 2000 || e < -2000) {
    ok = false;
    return {};
  }
  return dw_times_power_of_two(x, e);
}
vec2<dw_ball> scaled(const vec2<dw_ball>& x, long e, bool& ok) { return {scaled(x.x, e, ok), scaled(x.y, e, ok)}; }

/// planar_data::balls()' values from the double inputs.
CONCUR_DW_HOT planar_data::double_balls make_double_balls(const planar_data::double_inputs& in) {
  planar_data::double_balls b;
  std::array<bvec3, 3> r, n;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      r[i][d] = dw_exact(in.position[i][d]);
      n[i][d] = dw_exact(in.normal[i][d]);
    }
  b.u = sub3(r[1], r[0]);
  b.k = cross3(b.u, sub3(r[2], r[1]));
  b.kk = dot3(b.k, b.k);
  for (std::size_t i = 0; i < 3; ++i) {
    b.c[i] = dot3(n[i], b.k);
    b.nn[i] = dot3(n[i], n[i]);
    b.nk[i] = b.nn[i] * b.kk;
  }
  return b;
}

/// The lazy setup's formulas (planar.cpp, set_up_lazily) on the double inputs.
CONCUR_DW_HOT dw_setup from_doubles(const planar_data& data) {
  const planar_data::double_inputs& in = data.doubles();
  const planar_data::double_balls& b = data.balls();
  dw_setup out;
  bool ok = true;
  std::array<bvec3, 3> r, n;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      r[i][d] = dw_exact(in.position[i][d]);
      n[i][d] = dw_exact(in.normal[i][d]);
    }
  const bvec3& u = b.u;
  const bvec3& k3 = b.k;
  const bvec3 v = cross3(k3, u);
  const dw_ball kk = b.kk, uu = dot3(u, u), vv = dot3(v, v);
  const long a_r = in.a_r, iso_r = in.iso_r;
  const bvec3 w = sub3(r[2], r[0]);
  out.f.apex[0] = {dw_ball{}, dw_ball{}};
  out.f.apex[1] = {scaled(uu, iso_r - a_r, ok), dw_ball{}};
  out.f.apex[2] = {scaled(dot3(w, u), iso_r - a_r, ok), scaled(dot3(w, v), -a_r, ok)};
  for (int i = 0; i < 3; ++i) {
    if (!data.sector_exists(i)) {
      out.f.dir[i] = {};
      continue;
    }
    const dw_ball mu = dw_exact(in.mu[i]);
    const auto ui = static_cast<std::size_t>(i);
    const dw_ball &c = b.c[ui], &nn = b.nn[ui], &nk = b.nk[ui];
    const bvec3 nxk = cross3(n[i], k3);
    const dw_ball num = mu * mu * dot3(nxk, nxk) - c * c;
    const dw_ball root = sqrt(num * nn);
    const dw_ball nu = dot3(n[i], u), nv = dot3(n[i], v);
    const vec2<dw_ball> mnv{scaled(nu, iso_r, ok), nv}, mkn{-scaled(nv, iso_r, ok), kk * nu};
    const vec2<dw_ball> sv{nk * mnv.x, nk * mnv.y}, rw{root * mkn.x, root * mkn.y};
    const long g = in.g_r[static_cast<std::size_t>(i)];
    out.f.dir[i] = {scaled(sv - rw, -g, ok), scaled(sv + rw, -g, ok)};
  }
  out.frame_ok = ok;
  // The map: r_1 + x u / |u|^2 2^(a_r - iso_r) + y v / |v|^2 2^a_r (the
  // embedding's enclosures times the frame's scale), and the area's
  // 2^(2 a_r - iso_r - 1) / (|u|^2 |K|).
  bool map_ok = ok;
  for (int d = 0; d < 3; ++d) {
    out.origin[d] = r[0][d];
    out.u[d] = scaled(u[d] / uu, a_r - iso_r, map_ok);
    out.v[d] = scaled(v[d] / vv, a_r, map_ok);
  }
  out.map_ok = map_ok;
  ok = ok && map_ok;
  out.area_scale = scaled(dw_exact(1) / (uu * sqrt(kk)), 2 * a_r - iso_r - 1, ok);
  out.ok = ok;
  return out;
}

}  // namespace

const planar_data::double_balls& planar_data::balls() const {
  if (!balls_) {
    const nearest_rounding nearest;  // the balls' algorithms need it (no switch when the caller's is)
    balls_ = std::make_unique<double_balls>(make_double_balls(*doubles_));
  }
  return *balls_;
}

scaled_ball ball_of_by_gmp(const mpz_class& z, mpz_class& tmp) {
  const long bits = sgn(z) == 0 ? 0 : static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2));
  if (bits <= 53) return {dw_exact(mpz_get_d(z.get_mpz_t())), 0};
  const long e = bits - 53;
  mpz_tdiv_q_2exp(tmp.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(e));
  const double h = mpz_get_d(tmp.get_mpz_t());  // exact: 53 bits
  mpz_mul_2exp(tmp.get_mpz_t(), tmp.get_mpz_t(), static_cast<mp_bitcnt_t>(e));
  mpz_sub(tmp.get_mpz_t(), z.get_mpz_t(), tmp.get_mpz_t());  // |rest| < 2^e
  long ex = 0;
  const double m = mpz_get_d_2exp(&ex, tmp.get_mpz_t());  // rest = m 2^ex, m truncated
  const double l = std::ldexp(m, static_cast<int>(ex - e));
  scaled_ball out;
  double_word_detail::fast_two_sum(h, l, out.b.hi, out.b.lo);
  out.b.r = std::fabs(l) * 0x1p-52 + 0x1p-1060;
  out.e = e;
  return out;
}

/// z as a ball: its top 53 bits h (exact), then the rest's top 53 bits l
/// (truncated: within 2^-52 |l|); h + l normalised by Fast2Sum, exact.
/// The bits come from z's top limbs: the window w2 w1 w0 holds the top 192
/// bits of |z| (GMP's limbs are 64 bits here), h is its first 53, and l
/// the first 53 bits of the rest when they lie inside the window (or the
/// window holds every bit of z); otherwise, and for other limb layouts,
/// GMP's calls (ball_of_by_gmp), which give the same ball.
scaled_ball ball_of(const mpz_class& z, mpz_class& tmp) {
  if constexpr (sizeof(mp_limb_t) != 8 || GMP_NAIL_BITS != 0) {
    return ball_of_by_gmp(z, tmp);
  } else {
    const mpz_srcptr p = z.get_mpz_t();
    const long n = std::labs(static_cast<long>(p->_mp_size));
    if (n == 0) return {};
    const mp_limb_t* d = p->_mp_d;
    const int lead = __builtin_clzll(d[n - 1]);
    const long bits = 64 * n - lead;
    if (bits <= 53) return {dw_exact(mpz_get_d(p)), 0};
    auto limb = [&](long i) -> std::uint64_t { return i >= 0 ? d[i] : 0; };
    auto shifted = [&](long i) -> std::uint64_t {  // limb i moved up by `lead`, the next one's top below
      return lead == 0 ? limb(i) : (limb(i) << lead) | (limb(i - 1) >> (64 - lead));
    };
    const std::uint64_t w2 = shifted(n - 1), w1 = shifted(n - 2), w0 = shifted(n - 3);
    const bool complete = bits <= 192;  // no bit of z below the window
    const std::uint64_t h_bits = w2 >> 11;
    // The rest: window bits 138..0, r_hi its bits 138..64.
    using u128 = unsigned __int128;
    const u128 r_hi = (static_cast<u128>(w2 & 0x7ff) << 64) | w1;
    const std::uint64_t r_top = static_cast<std::uint64_t>(r_hi >> 64), r_mid = static_cast<std::uint64_t>(r_hi);
    const int top = r_top != 0   ? 128 + 63 - __builtin_clzll(r_top)
                    : r_mid != 0 ? 64 + 63 - __builtin_clzll(r_mid)
                    : w0 != 0    ? 63 - __builtin_clzll(w0)
                                 : -1;  // the rest's leading bit in the window
    if (!complete && top < 52) return ball_of_by_gmp(z, tmp);  // the rest's 53 bits reach below the window
    const double sign = p->_mp_size < 0 ? -1.0 : 1.0;
    double l = 0;  // +0 for a rest of 0, as mpz_get_d_2exp gives
    if (top >= 0) {
      const int shift = top >= 52 ? top - 52 : 0;  // window bit of l's last bit
      const std::uint64_t l_bits =
          shift >= 64 ? static_cast<std::uint64_t>(r_hi >> (shift - 64))
                      : static_cast<std::uint64_t>((((r_hi << 64) | w0) >> shift)) & ((std::uint64_t{1} << 53) - 1);
      // Window bit 139 is h's last bit, worth 2^e: l is the rest over 2^e.
      l = sign * std::ldexp(static_cast<double>(l_bits), shift - 139);
    }
    scaled_ball out;
    double_word_detail::fast_two_sum(sign * static_cast<double>(h_bits), l, out.b.hi, out.b.lo);
    out.b.r = std::fabs(l) * 0x1p-52 + 0x1p-1060;
    out.e = bits - 53;
    return out;
  }
}

namespace {

dw_ball at(const scaled_ball& x, long extra, bool& ok) { return scaled(x.b, x.e + extra, ok); }

/// Whether a direction coordinate's ball lost bits to cancellation: its
/// radius above 2^-97 of its value (the double-word stage's inputs then
/// lose precision, ladder.hpp).
bool cancelled(const dw_ball& b) { return !b.exact_zero() && !(b.r * 0x1p97 <= std::fabs(b.hi)); }

/// A direction coordinate x = (S - sqrt(D) W) 2^-g (or with +, `bad`) from
/// its conjugate y = (S + sqrt(D) W) 2^-g (`good`, not cancelled) as
/// x = (S^2 - D W^2) 2^-2g / y: the numerator exact in integers, so the
/// ball keeps its ~2^-100 relative radius however close x is to 0.  `bad`
/// is kept when the conjugate is no better (out of range, or y not clearly
/// away from 0).
void conjugate(dw_ball& bad, const dw_ball& good, const sector_exact& se, std::size_t k, long g,
               std::array<mpz_class, 2>& scratch) {
  mpz_ptr n = scratch[0].get_mpz_t(), t = scratch[1].get_mpz_t();
  mpz_mul(t, se.w[k].get_mpz_t(), se.w[k].get_mpz_t());
  if (se.d != 1) mpz_mul(t, t, se.d.get_mpz_t());
  mpz_mul(n, se.s[k].get_mpz_t(), se.s[k].get_mpz_t());
  mpz_sub(n, n, t);  // S^2 - D W^2
  const scaled_ball num = ball_of(scratch[0], scratch[1]);
  bool ok = true;
  const dw_ball x = scaled(num.b / good, num.e - 2 * g, ok);
  if (ok && x.finite() && !(x.r > bad.r)) bad = x;
}

/// From the integer data (either setup; planar.hpp says how the interval
/// frame scales them).
CONCUR_DW_HOT dw_setup from_integers(const planar_data& data, const planar_input& in) {
  dw_setup out;
  bool ok = true;
  mpz_class tmp;
  std::array<mpz_class, 2> scratch;  // conjugate's
  auto ball = [&](const mpz_class& z) { return ball_of(z, tmp); };
  const long a = data.apex_exponent();
  for (int i = 0; i < 3; ++i) {
    const std::array<mpz_class, 2>& p = data.apex(i);
    out.f.apex[i] = {at(ball(p[0]), -a, ok), at(ball(p[1]), -a, ok)};
  }
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = data.exact_sector(i);
    if (!se.exists) {
      out.f.dir[i] = {};
      continue;
    }
    const long g = data.direction_exponent(i), h = data.radicand_exponent(i);
    const dw_ball root = sqrt(at(ball(se.d), -2 * h, ok));
    const vec2<dw_ball> s{at(ball(se.s[0]), -g, ok), at(ball(se.s[1]), -g, ok)};
    const vec2<dw_ball> w{at(ball(se.w[0]), h - g, ok), at(ball(se.w[1]), h - g, ok)};
    const vec2<dw_ball> rw{root * w.x, root * w.y};
    out.f.dir[i] = {s - rw, s + rw};
    for (std::size_t k = 0; k < 2; ++k) {
      dw_ball& m = k == 0 ? out.f.dir[i][minus].x : out.f.dir[i][minus].y;
      dw_ball& p = k == 0 ? out.f.dir[i][plus].x : out.f.dir[i][plus].y;
      if (cancelled(m)) conjugate(m, p, se, k, g, scratch);
      else if (cancelled(p)) conjugate(p, m, se, k, g, scratch);
    }
  }
  out.frame_ok = ok;
  // r_1 + x 2^a u / (|u|^2 L 2^iso) + y 2^a v / (|v|^2 L) (area.cpp's
  // integer map), the area 2^(2a - 1 - iso) / (L^2 |u|^2 |K|).
  const integer_axes& ax = data.axes();
  const long iso = data.iso();
  const scaled_ball l = ball(ax.l), uu = ball(ax.uu), vv = ball(ax.vv), kk = ball(ax.kk);
  bool map_ok = ok;
  for (int d = 0; d < 3; ++d) {
    const mpq_class& o = (*in.position[0])[static_cast<std::size_t>(d)];
    out.origin[d] = at(ball(o.get_num()) / ball(o.get_den()), 0, map_ok);
    out.u[d] = at(ball(ax.u[d]) / (uu * l), a - iso, map_ok);
    out.v[d] = at(ball(ax.v[d]) / (vv * l), a, map_ok);
  }
  out.map_ok = map_ok;
  ok = ok && map_ok;
  out.area_scale = at(scaled_ball{dw_exact(1), 0} / (l * l * uu * sqrt(kk)), 2 * a - 1 - iso, ok);
  out.ok = ok;
  return out;
}

/// Whether the frame's balls (f) are finite.
bool frame_finite(const dw_setup& s) {
  auto fine = [](const dw_ball& x) { return x.finite(); };
  for (int i = 0; i < 3; ++i) {
    if (!fine(s.f.apex[i].x) || !fine(s.f.apex[i].y)) return false;
    for (int sd = 0; sd < 2; ++sd)
      if (!fine(s.f.dir[i][sd].x) || !fine(s.f.dir[i][sd].y)) return false;
  }
  return true;
}

/// Whether the map's balls (origin, u, v) are finite.
bool map_finite(const dw_setup& s) {
  auto fine = [](const dw_ball& x) { return x.finite(); };
  for (int d = 0; d < 3; ++d)
    if (!fine(s.origin[d]) || !fine(s.u[d]) || !fine(s.v[d])) return false;
  return true;
}

}  // namespace

dw_setup make_dw_setup(const planar_data& data, const planar_input& in) {
  const nearest_rounding nearest;
  dw_setup out = data.from_doubles() ? from_doubles(data) : from_integers(data, in);
  out.frame_ok = out.frame_ok && frame_finite(out);
  out.map_ok = out.map_ok && out.frame_ok && map_finite(out);
  out.ok = out.ok && out.map_ok && out.area_scale.finite();
  return out;
}

}  // namespace concur::detail
