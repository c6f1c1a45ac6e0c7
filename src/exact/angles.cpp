// A grasp's printed sector angles, faithfully rounded (angles.hpp).
#include "exact/angles.hpp"

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>

#include "exact/dw_atan.hpp"
#include "exact/dw_frame.hpp"
#include "exact/mp_interval.hpp"
#include "exact/planar.hpp"
#include "exact/rounding.hpp"

namespace concur::detail {
namespace {

// --- The last stage: MPFR with directed rounding, from the exact integers.

mpfr_rnd_t opposite(mpfr_rnd_t rnd) { return rnd == MPFR_RNDD ? MPFR_RNDU : MPFR_RNDD; }

/// atan(t) 180 / pi into out, rounded in direction rnd, for t >= 0 a bound
/// on the tangent in the same direction (t is overwritten).  Every step is
/// monotone increasing in t (the division by pi decreasing in pi).
void degrees_of(mpfr_t out, mpfr_t t, mpfr_rnd_t rnd) {
  mpfr_t pi;
  mpfr_init2(pi, mpfr_get_prec(out));
  mpfr_atan(t, t, rnd);
  mpfr_mul_ui(t, t, 180, rnd);
  mpfr_const_pi(pi, opposite(rnd));
  mpfr_div(out, t, pi, rnd);
  mpfr_clear(pi);
}

/// atan(sqrt(n / d)) 180 / pi, n, d > 0, rounded in direction rnd.
void bound_of_tan2(mpfr_t out, const mpz_class& n, const mpz_class& d, mpfr_rnd_t rnd) {
  mpfr_t t, s;
  mpfr_inits2(mpfr_get_prec(out), t, s, (mpfr_ptr) nullptr);
  mpfr_set_z(t, n.get_mpz_t(), rnd);
  mpfr_set_z(s, d.get_mpz_t(), opposite(rnd));
  mpfr_div(t, t, s, rnd);
  mpfr_sqrt(t, t, rnd);
  degrees_of(out, t, rnd);
  mpfr_clears(t, s, (mpfr_ptr) nullptr);
}

/// A pyramid wedge's half opening angle theta / 2 from x = |a x b|^2 > 0,
/// y = |a|^2 |b|^2 and z = a.b, rounded in direction rnd: tan(theta / 2) =
/// sqrt(x) / (sqrt(y) + z) when z >= 0, (sqrt(y) - z) / sqrt(x) when z < 0
/// (sin / (1 + cos) and (1 - cos) / sin: no cancellation either way).
void bound_of_half_wedge(mpfr_t out, const mpz_class& x, const mpz_class& y, const mpz_class& z, mpfr_rnd_t rnd) {
  const mpfr_rnd_t opp = opposite(rnd);
  mpfr_t num, den;
  mpfr_inits2(mpfr_get_prec(out), num, den, (mpfr_ptr) nullptr);
  const bool acute = sgn(z) >= 0;
  const mpz_class &up = acute ? x : y, &down = acute ? y : x;
  mpfr_set_z(num, up.get_mpz_t(), rnd);
  mpfr_sqrt(num, num, rnd);
  mpfr_set_z(den, down.get_mpz_t(), opp);
  mpfr_sqrt(den, den, opp);
  if (acute)
    mpfr_add_z(den, den, z.get_mpz_t(), opp);
  else
    mpfr_sub_z(num, num, z.get_mpz_t(), rnd);
  mpfr_div(num, num, den, rnd);
  degrees_of(out, num, rnd);
  mpfr_clears(num, den, (mpfr_ptr) nullptr);
}

/// The double c = RN(lo) when [lo, hi] lies strictly between c's neighbours
/// (then c is a faithful rounding of every real in it).
std::optional<double> faithful_between(const mpfr_t lo, const mpfr_t hi) {
  const double c = mpfr_get_d(lo, MPFR_RNDN);
  if (mpfr_cmp_d(lo, std::nextafter(c, -HUGE_VAL)) > 0 && mpfr_cmp_d(hi, std::nextafter(c, HUGE_VAL)) < 0) return c;
  return std::nullopt;
}

/// The angle `bound` encloses (bound(out, rnd) rounds in direction rnd at
/// out's precision), faithfully rounded, with its decimal when it is below
/// 2^-1022: at 128 bits the enclosure is within about 2^-120 of the angle
/// relatively, far inside half an ulp (and the decimal of its lower end
/// within one unit of the 17th digit), so the loop ends there (it doubles
/// the precision otherwise).
template <class Bound>
certified_angle faithful_by_mpfr(const Bound& bound) {
  // mpfr_atan and mpfr_const_pi keep per-thread caches (pi, a pool of
  // integers); freed here, since a thread that ends leaks them (the stream's
  // workers, a caller's threads).  The stage is rare; pi at 128 bits is cheap.
  struct free_caches {
    ~free_caches() { mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE); }
  } on_return;
  for (long prec = 128;; prec *= 2) {
    mpfr_t lo, hi;
    mpfr_inits2(prec, lo, hi, (mpfr_ptr) nullptr);
    bound(lo, MPFR_RNDD);
    bound(hi, MPFR_RNDU);
    const std::optional<double> c = faithful_between(lo, hi);
    certified_angle out;
    if (c) {
      out.value = *c;
      if (mpfr_sgn(hi) > 0 && mpfr_cmp_d(hi, 0x1p-1022) < 0) out.decimal = decimal_of(lo);
    }
    mpfr_clears(lo, hi, (mpfr_ptr) nullptr);
    if (c) return out;
  }
}

// --- The ball stage.

/// The faithful rounding the ball stage shows for tan^2 = x (a scaled ball),
/// if any (faithful_double gives nothing below 2^-1021: those go on to MPFR).
std::optional<double> by_balls(const scaled_ball& x) { return faithful_double(dw_atan_sqrt_degrees(x.b, x.e)); }

/// atan(sqrt(n / d)) 180 / pi faithfully rounded, n >= 0, d >= 0, not both
/// 0 (d = 0: 90), for an angle the first balls left: balls of the exact
/// integers (which settle what cancellation in the doubles' balls left
/// open, e.g. num near a tie), then MPFR.
certified_angle angle_of_tan2(const mpz_class& n, const mpz_class& d) {
  if (sgn(n) == 0) return {0, ""};
  if (sgn(d) == 0) return {90, ""};
  mpz_class tmp;
  const scaled_ball bn = ball_of(n, tmp), bd = ball_of(d, tmp);
  if (const std::optional<double> c = by_balls(bn / bd)) return {*c, ""};
  return faithful_by_mpfr([&](mpfr_t out, mpfr_rnd_t rnd) { bound_of_tan2(out, n, d, rnd); });
}

/// The ball stage's angles, each empty when the balls do not settle it.
struct double_angles {
  std::array<std::optional<double>, 3> delta, half;
};

/// The lazy setup's angles straight from the double inputs, in balls: K =
/// (r_2 - r_1) x (r_3 - r_2), c = n.K, N k = |n|^2 |K|^2, perp = N k - c^2
/// (Lagrange; a normal within about 2^-30 of K cancels too much for the
/// balls and goes on to MPFR), num = mu^2 perp - c^2.
CONCUR_DW_HOT double_angles angles_from_doubles(const planar_data& data) {
  const planar_data::double_inputs& in = data.doubles();
  const planar_data::double_balls& b = data.balls();  // K, |K|^2, n.K, N k, shared with the double-word frame
  double_angles out;
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const dw_ball &c = b.c[ui], &nk = b.nk[ui];
    const dw_ball c2 = c * c, perp = nk - c2;
    out.delta[i] = by_balls({c2 / perp, 0});
    if (!data.sector_exists(i)) continue;
    const dw_ball mu = dw_exact(in.mu[i]);
    out.half[i] = by_balls({(mu * mu * perp - c2) / nk, 0});
  }
  return out;
}

/// The integer setup's angles from its balls (planar.cpp, angle_balls).
double_angles angles_from_integer_balls(const planar_data& data) {
  double_angles out;
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = data.sector(i);
    if (!se.angle_balls) continue;
    out.delta[i] = by_balls(se.tan2_delta);
    if (se.pyramid_edges > 0 ? se.cone_sector : se.exists) out.half[i] = by_balls(se.tan2_psi);
  }
  return out;
}

/// The wedge's half-angle (bound_of_half_wedge's forms) in balls of the
/// integers x, y, z, if they settle it.
std::optional<double> half_wedge_by_balls(const mpz_class& x, const mpz_class& y, const mpz_class& z) {
  mpz_class tmp;
  const scaled_ball sx = sqrt(ball_of(x, tmp)), sy = sqrt(ball_of(y, tmp)), bz = ball_of(z, tmp);
  const long dz = bz.e - sy.e;  // z at sqrt(y)'s scale
  if (dz > 2000 || dz < -2000) return std::nullopt;
  const dw_ball zb = dw_times_power_of_two(bz.b, dz);
  const scaled_ball t = sgn(z) >= 0 ? scaled_ball{sx.b / (sy.b + zb), sx.e - sy.e}
                                    : scaled_ball{(sy.b - zb) / sx.b, sy.e - sx.e};
  return by_balls(t * t);
}

/// Half the opening angle of the wedge between the integer directions a and
/// b (not parallel): balls of the integers, then MPFR (pyramids always take
/// the integer setup).
certified_angle half_wedge_angle(const std::array<mpz_class, 3>& a, const std::array<mpz_class, 3>& b) {
  mpz_class x = 0, y, z = 0, aa = 0, bb = 0;
  for (int d = 0; d < 3; ++d) {
    const int p = (d + 1) % 3, q = (d + 2) % 3;
    const mpz_class cd = a[p] * b[q] - a[q] * b[p];
    x += cd * cd;
    z += a[d] * b[d];
    aa += a[d] * a[d];
    bb += b[d] * b[d];
  }
  y = aa * bb;
  if (const std::optional<double> c = half_wedge_by_balls(x, y, z)) return {*c, ""};
  return faithful_by_mpfr([&](mpfr_t out, mpfr_rnd_t rnd) { bound_of_half_wedge(out, x, y, z, rnd); });
}

}  // namespace

std::array<sector_angles, 3> angles_of(const planar_data& data, const planar_input& in) {
  const nearest_rounding nearest;  // the balls' algorithms need it
  std::array<sector_angles, 3> out;
  const double_angles fast = data.from_doubles() ? angles_from_doubles(data) : angles_from_integer_balls(data);
  std::optional<std::array<angle_integers, 3>> ints;  // on first need
  auto integers = [&]() -> const std::array<angle_integers, 3>& {
    if (!ints) ints = angle_integers_of(in);
    return *ints;
  };
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    sector_angles& s = out[ui];
    const sector_exact& se = data.sector(i);
    if (fast.delta[ui]) s.delta.value = *fast.delta[ui];
    else s.delta = angle_of_tan2(integers()[ui].c2, integers()[ui].perp);
    if (se.pyramid_edges > 0) {
      if (se.cone_sector)  // the circular cone's psi, beside the wedge
        s.cone_half = fast.half[ui] ? certified_angle{*fast.half[ui], ""}
                                    : angle_of_tan2(integers()[ui].num, integers()[ui].den);
      if (se.exists) s.half = half_wedge_angle(se.boundary3[0], se.boundary3[1]);
      continue;
    }
    if (!se.exists) continue;
    if (fast.half[ui]) s.half = certified_angle{*fast.half[ui], ""};
    else s.half = angle_of_tan2(integers()[ui].num, integers()[ui].den);
  }
  return out;
}

}  // namespace concur::detail
