// The canonical force-closure witness: the kept extreme rays over G's rows
// normalised and rounded to a fixed grid, from double intervals or from
// 320-bit enclosures of the exact rows (docs/cli.md, docs/forces.md).
#include "canonical_witness.hpp"

#include <mpfr.h>

#include <cmath>
#include <optional>

namespace concur::detail {
namespace {

/// The sum over the kept extreme rays of cross(unit[m], unit[n]), each with its sign.
std::array<double, 3> sum_over_kept(const std::array<std::array<double, 3>, 6>& unit,
                                    const std::vector<ray_of_cone>& kept) {
  std::array<double, 3> sum = {0, 0, 0};
  for (const ray_of_cone& k : kept) {
    const auto& u = unit[k.m];
    const auto& v = unit[k.n];
    const std::array<double, 3> c = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    for (int t = 0; t < 3; ++t) sum[t] = k.sign > 0 ? sum[t] + c[t] : sum[t] - c[t];
  }
  return sum;
}

/// The point of the grid 2^-bits Z (bits <= 52) nearest every real of
/// [lo, hi] (floor(x 2^bits + 1/2), in exact operations), when they share one.
std::optional<double> grid_point(double lo, double hi, int bits) {
  auto nearest = [bits](double x) {  // x 2^bits and y - floor(y) are exact (|y| <= 2^54)
    const double y = std::ldexp(x, bits), k = std::floor(y);
    return y - k >= 0.5 ? k + 1 : k;
  };
  if (!(std::isfinite(lo) && std::isfinite(hi) && std::fabs(lo) <= 2 && std::fabs(hi) <= 2)) return std::nullopt;
  const double a = nearest(lo), b = nearest(hi);
  if (a != b) return std::nullopt;
  return std::ldexp(a, -bits);
}

/// The same for an MPFR interval (floor(x 2^bits + 1/2) exactly, at more bits).
std::optional<double> grid_point(const mp_interval& v, int bits) {
  if (!mpfr_number_p(v.lo()) || !mpfr_number_p(v.hi())) return std::nullopt;
  if (mpfr_cmpabs_ui(v.lo(), 2) > 0 || mpfr_cmpabs_ui(v.hi(), 2) > 0) return std::nullopt;
  mpfr_t y;
  mpfr_init2(y, v.precision() + 40);
  auto nearest = [&](mpfr_srcptr x) {
    mpfr_mul_2si(y, x, bits, MPFR_RNDN);  // exact
    mpfr_add_d(y, y, 0.5, MPFR_RNDN);     // exact: |y| < 2^55 and 40 more bits
    return mpfr_get_si(y, MPFR_RNDD);    // the floor
  };
  const long a = nearest(v.lo()), b = nearest(v.hi());
  mpfr_clear(y);
  if (a != b) return std::nullopt;
  return std::ldexp(static_cast<double>(a), -bits);  // |a| <= 2^54: exact
}

/// The row enclosed by `row` normalised in intervals and rounded to the grid
/// 2^-bits Z into `out`, when the enclosure fixes every grid point (upward
/// rounding).
bool unit_row_on_grid(const std::array<interval, 3>& row, int bits, std::array<double, 3>& out) {
  const interval n = sqrt_upward(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
  if (!(n.inf() > 0)) return false;
  for (std::size_t t = 0; t < 3; ++t) {
    const interval u = row[t] / n;
    const std::optional<double> x = grid_point(u.inf(), u.sup(), bits);
    if (!x) return false;
    out[t] = *x;
  }
  return true;
}

/// The sum of the kept extreme rays of the rows normalised to unit length
/// and rounded to the grid 2^-bits Z (an approximation; the caller checks the
/// forces it gives).  Each row is the frame's cross product with one
/// direction, so the frame's per-direction scales and the input's scale only
/// scale rows: normalised, they are the geometry's own, and rounded to a
/// fixed grid they are the same doubles however the frame was set up and at
/// any input scale, so the witness, its forces and its lines' meeting point
/// are too (docs/cli.md).
///
/// Each unit row comes from the interval frame when its enclosure fixes
/// every coordinate's grid point; otherwise from the double-word balls'
/// frame (prepared::dw(), about 2^-97 relatively: near ties whose rows
/// cancel leave it), then from MPFR enclosures of the
/// exact rows (ladder precision), which fix it unless a coordinate lies
/// within about 2^-300 of a grid cell's edge; a row neither fixes (a zero
/// row, whose enclosures hold 0) is the MPFR row's midpoint normalised in
/// doubles, as the witness was before it was rounded to the grid.
}  // namespace

/// The point of the grid 2^-bits Z (bits <= 52) nearest every real of the
/// ball b (floor(x 2^bits + 1/2)), when they share one.  With y = hi 2^bits,
/// l = lo 2^bits and s = r 2^bits (exact: scaling up by a power of two, |y|
/// <= 2^53, |l| <= ulp(y) / 2 <= 1) and k an integer nearest y (as above;
/// for -1/2 < y < 0, y - floor(y) may round, never below 1/2, and k = 0
/// all the same), t = y - k is exact (|t| <= 1/2: Sterbenz when
/// |y| >= 1, and k in {-1, 0, 1} otherwise).  t is a multiple of ulp(y), as
/// 1/2 is when ulp(y) <= 1/2, so l (below half an ulp) moves y + l into
/// another cell only from t = -1/2 (k rounds half up): then k - 1 and
/// t = 1/2 when l < 0 (with ulp(y) >= 1, t = 0).  The reals of the ball,
/// scaled, are k + t + l +- s; they all have k when both distances to the
/// cell's edges, d1 = (1/2 + t) + l and d2 = (1/2 - t) - l, exceed s.  Each
/// is computed with two roundings (of a sum below 1, then one below 2 in
/// magnitude), so within 2^-53 + 2^-52 < 2^-51 of its value; and
/// RN(RN(s (1 + 2^-50)) + 2^-48) >= s + 2^-48 - 2^-52 for s <= 2 (a larger
/// s never passes: d1, d2 <= 2 + 2^-51), so d~ above it proves d > s.
/// Rounding to nearest.
std::optional<double> grid_point(const dw_ball& b, int bits) {
  if (!b.finite()) return std::nullopt;
  if (b.exact_zero()) return 0.0;
  if (!(std::fabs(b.hi) <= 2)) return std::nullopt;
  const double y = std::ldexp(b.hi, bits), l = std::ldexp(b.lo, bits), s = std::ldexp(b.r, bits);
  const double f = std::floor(y);
  double k = y - f >= 0.5 ? f + 1 : f, t = y - k;  // t in [-1/2, 1/2)
  if (t == -0.5 && l < 0) {  // hi on an edge, the real below it
    k -= 1;
    t = 0.5;
  }
  const double d1 = (0.5 + t) + l, d2 = (0.5 - t) - l;
  const double need = s * (1 + 0x1p-50) + 0x1p-48;
  if (!(d1 > need && d2 > need)) return std::nullopt;
  return std::ldexp(k, -bits);
}

namespace {
/// The grid points of row / n (n its length, in the row's number type),
/// when every coordinate's enclosure fixes one.
template <class F>
std::optional<std::array<double, 3>> grid_row(const row3<F>& row, const F& n, int bits) {
  std::array<double, 3> u;
  for (std::size_t t = 0; t < 3; ++t) {
    const std::optional<double> x = grid_point(row[t] / n, bits);
    if (!x) return std::nullopt;
    u[t] = *x;
  }
  return u;
}
}  // namespace

unit_rows unit_rows_by_balls(const frame<dw_ball>& f, int bits, const std::array<bool, 6>& skip) {
  const nearest_rounding nearest;
  const six_rows<dw_ball> rows = internal_force_rows(f);
  unit_rows out;
  for (std::size_t p = 0; p < 6; ++p) {
    if (skip[p]) continue;
    const dw_ball n = sqrt(rows[p][0] * rows[p][0] + rows[p][1] * rows[p][1] + rows[p][2] * rows[p][2]);
    out[p] = grid_row(rows[p], n, bits);  // an exact-zero row's length decides nothing
  }
  return out;
}

unit_rows unit_rows_by_mpfr(const six_rows<mp_interval>& rows, int bits, const std::array<bool, 6>& skip) {
  unit_rows out;
  for (std::size_t p = 0; p < 6; ++p) {
    if (skip[p]) continue;
    std::array<double, 3> u;
    {  // the 320-bit row enclosed in doubles (one rounding outward each), normalised in intervals
      CGAL::Protect_FPU_rounding<true> guard;
      std::array<interval, 3> row;
      for (std::size_t t = 0; t < 3; ++t)
        row[t] = interval(mpfr_get_d(rows[p][t].lo(), MPFR_RNDD), mpfr_get_d(rows[p][t].hi(), MPFR_RNDU));
      if (unit_row_on_grid(row, bits, u)) {
        out[p] = u;
        continue;
      }
    }
    const mp_interval n = (rows[p][0] * rows[p][0] + rows[p][1] * rows[p][1] + rows[p][2] * rows[p][2]).sqrt();
    if (mpfr_sgn(n.lo()) > 0) out[p] = grid_row(rows[p], n, bits);
  }
  return out;
}

std::array<double, 3> canonical_witness(const prepared& pr, const std::vector<ray_of_cone>& kept, int bits) {
  std::array<std::array<double, 3>, 6> g;
  std::array<bool, 6> fixed{};
  bool all = true;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const six_rows<interval> rows = internal_force_rows(pr.interval_frame());
    for (std::size_t p = 0; p < 6; ++p) {
      fixed[p] = unit_row_on_grid(rows[p], bits, g[p]);
      all = all && fixed[p];
    }
  }
  if (!all) {  // the double-word balls' frame (the interval frame's numbers), when it is there
    if (const dw_setup* dw = pr.dw()) {
      const unit_rows rows = unit_rows_by_balls(dw->f, bits, fixed);
      all = true;
      for (std::size_t p = 0; p < 6; ++p) {
        if (rows[p]) {
          g[p] = *rows[p];
          fixed[p] = true;
        }
        all = all && fixed[p];
      }
    }
  }
  if (!all) {  // MPFR enclosures of the exact rows, at the interval frame's scale
    const six_rows<mp_interval> rows = internal_force_rows(pr.mp_frame());
    const unit_rows units = unit_rows_by_mpfr(rows, bits, fixed);
    for (std::size_t p = 0; p < 6; ++p) {
      if (fixed[p]) continue;
      if (units[p]) {
        g[p] = *units[p];
        continue;
      }
      for (std::size_t t = 0; t < 3; ++t)
        g[p][t] = 0.5 * mpfr_get_d(rows[p][t].lo(), MPFR_RNDN) + 0.5 * mpfr_get_d(rows[p][t].hi(), MPFR_RNDN);
      const double len = std::hypot(g[p][0], g[p][1], g[p][2]);
      if (len > 0 && std::isfinite(len))
        for (double& x : g[p]) x /= len;
    }
  }
  return sum_over_kept(g, kept);
}

}  // namespace concur::detail
