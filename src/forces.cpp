// Exact force closure of a three-finger grasp: the internal-force cone's
// extreme rays, a witness, and its lines of action (docs/forces.md).
#include "concur/forces.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "area.hpp"
#include "canonical_witness.hpp"
#include "internal.hpp"
#include "printed_forces.hpp"

namespace concur {
namespace detail {

namespace {

/// x 2^k (k >= 0) in an exact frame's number type.
inline exact_int times_two_to(const exact_int& x, long k) { return x * to_exact(mpz_class(1) << static_cast<mp_bitcnt_t>(k)); }
inline element times_two_to(const element& x, long k) {
  return x * element(x.r, to_exact(mpz_class(1) << static_cast<mp_bitcnt_t>(k)));
}

/// w = sum of the candidate extreme rays kept, over F, the same witness in
/// every frame up to one positive factor (so that every stage of a sign
/// evaluates one polynomial).  The scaled frames (filter, interval, double
/// word, MPFR: contact i's directions times 2^-g_i, g = direction exponents)
/// define it: there g_m x g_n is the exact one times 2^-(g_c(m) + g_c(n))
/// (c(p) the contact of row p; the apexes' common factor aside), so in the
/// exact frames each term is scaled by 2^(top - g_c(m) - g_c(n)), top the
/// largest of those sums over the kept rays.
template <class F>
row3<F> witness(const frame<F>& f, const std::vector<ray_of_cone>& kept, const std::array<long, 3>& exponent) {
  constexpr bool exact = std::is_same_v<F, element> || std::is_same_v<F, exact_int>;
  auto pair_exponent = [&](const ray_of_cone& r) {
    return exponent[static_cast<std::size_t>(r.m / 2)] + exponent[static_cast<std::size_t>(r.n / 2)];
  };
  long top = 0;
  if constexpr (exact)
    for (std::size_t k = 0; k < kept.size(); ++k) top = k == 0 ? pair_exponent(kept[k]) : std::max(top, pair_exponent(kept[k]));
  const auto g = internal_force_rows(f);
  row3<F> w = {zero_like(g[0][0]), zero_like(g[0][0]), zero_like(g[0][0])};
  for (const ray_of_cone& r : kept) {
    row3<F> c = cross3(g[r.m], g[r.n]);
    if constexpr (exact)
      if (const long k = top - pair_exponent(r); k > 0)
        for (F& x : c) x = times_two_to(x, k);
    for (int t = 0; t < 3; ++t) w[t] = r.sign > 0 ? w[t] + c[t] : w[t] - c[t];
  }
  return w;
}

/// The direction exponents of the scaled frames (planar_data).
std::array<long, 3> direction_exponents(const prepared& pr) {
  return {pr.data().direction_exponent(0), pr.data().direction_exponent(1), pr.data().direction_exponent(2)};
}

struct make_rows {
  template <class F>
  six_rows<F> operator()(const frame<F>& f) const {
    return internal_force_rows(f);
  }
};
struct make_witness {
  const std::vector<ray_of_cone>* kept;
  std::array<long, 3> exponent;
  template <class F>
  row3<F> operator()(const frame<F>& f) const {
    return witness(f, *kept, exponent);
  }
};
using rows_cache = frame_cache<six_rows, make_rows>;
using witness_cache = frame_cache<row3, make_witness>;

/// A witness given as doubles (their exact values), in every frame's number
/// type, scaled by a power of two to integers in the exact ones (the
/// predicates are homogeneous in the witness).
struct make_fixed_witness {
  std::array<double, 3> a;
  template <class F>
  row3<F> operator()(const frame<F>& f) const {
    if constexpr (std::is_same_v<F, filtered>) {
      CGAL::Protect_FPU_rounding<true> guard;
      bool ok = true;
      return {filter_input(interval(a[0]), ok), filter_input(interval(a[1]), ok), filter_input(interval(a[2]), ok)};
    } else if constexpr (std::is_same_v<F, interval>) {
      return {interval(a[0]), interval(a[1]), interval(a[2])};
    } else if constexpr (std::is_same_v<F, double_word>) {
      bool ok = true;  // the witness is finite (checked where it is made)
      return {double_word_exact(a[0], ok), double_word_exact(a[1], ok), double_word_exact(a[2], ok)};
    } else if constexpr (std::is_same_v<F, dw_ball>) {
      return {dw_exact(a[0]), dw_exact(a[1]), dw_exact(a[2])};
    } else if constexpr (std::is_same_v<F, mp_interval>) {
      const long p = f.apex[0].x.precision();  // >= 53: the doubles are exact
      auto of = [&](double x) { return mp_interval::between(mpq_class(x), mpq_class(x), p); };
      return {of(a[0]), of(a[1]), of(a[2])};
    } else {
      long shift = 0;
      const std::array<mpz_class, 3> z = dyadic(a, shift);
      if constexpr (std::is_same_v<F, exact_int>) {
        return {to_exact(z[0]), to_exact(z[1]), to_exact(z[2])};
      } else {
        const radicands* r = f.apex[0].x.r;
        return {element(r, to_exact(z[0])), element(r, to_exact(z[1])), element(r, to_exact(z[2]))};
      }
    }
  }
};
using fixed_witness_cache = frame_cache<row3, make_fixed_witness>;

/// The witness's lines of action r_i + t f_i (exact: parallel or meeting,
/// the point in the closed triangle or not; the point approximated from the
/// printed forces f).  `cache` holds the witness in every frame, `w_f` its
/// filter value.
template <class Cache>
void lines_of(const prepared& pr, Cache& cache, const row3<filtered>& w_f,
              const std::array<std::array<double, 3>, 3>& r, const std::array<std::array<double, 3>, 3>& f,
              internal_force_witness& wit) {
  const frame<filtered>& ff = pr.filter_frame();
  // Parallel iff cross(f_1, f_2) = 0.  The witness's forces in the filter,
  // for the quick values of the signs below.
  const vec2<filtered> f1_f = internal_force(ff, w_f, 0), f2_f = internal_force(ff, w_f, 1);
  const filtered den_f = cross(f1_f, f2_f);
  const int den = pr.sign(witness_lines_orientation<Cache>{&cache}, den_f).value;
  if (den == 0) {
    wit.meet = lines_meet::parallel;
    return;
  }
  wit.meet = lines_meet::point;
  // p = r1 + t f1 with t = cross(r2 - r1, f2) / cross(f1, f2).  p lies in the
  // closed triangle iff den * cross(r_{i+1} - r_i, p - r_i) has sign(den) or is 0
  // for all i, where den (p - r_i) = den (r1 - r_i) + N f1.
  bool inside = true;
  const filtered nn_f = cross(ff.apex[1] - ff.apex[0], f2_f);
  for (int i = 0; i < 3 && inside; ++i) {
    using pred = meeting_point_against_edge<Cache>;
    const filtered quick = pred::eval(den_f, nn_f, ff.apex[(i + 1) % 3] - ff.apex[i], ff.apex[0] - ff.apex[i], f1_f);
    const int s = pr.sign(pred{i, &cache}, quick).value;
    inside = s == 0 || s == den;
  }
  wit.point_in_triangle = inside;
  // The point itself, from the witness's exact value in each frame:
  // P / W = (den r_1 + N f_1) / den, certified as a vertex is (area.hpp).
  auto meeting = [&](const auto& fr) {
    const auto& w = cache.of(fr);
    const auto f1 = internal_force(fr, w, 0), f2 = internal_force(fr, w, 1);
    const auto d = cross(f1, f2);
    const auto n = cross(fr.apex[1] - fr.apex[0], f2);
    return homogeneous_point<std::decay_t<decltype(d)>>{d * fr.apex[0].x + n * f1.x, d * fr.apex[0].y + n * f1.y, d};
  };
  homogeneous_point<interval> quick;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    quick = meeting(pr.interval_frame());
  }
  auto balls = [&](const dw_setup& s) { return meeting(s.f); };  // certified_point sets rounding to nearest
  if (const auto p = certified_point(pr, quick, balls, [&] { return meeting(pr.exact_frame()); })) {
    wit.point = p->value;
    if (p->out_of_range()) wit.point_decimal = p->decimal;
    return;
  }
  // Never seen: the least-squares meeting of the printed forces' lines.
  const double d12[3] = {r[1][0] - r[0][0], r[1][1] - r[0][1], r[1][2] - r[0][2]};
  const auto& f1 = f[0];
  const auto& f2 = f[1];
  const double a11 = f1[0] * f1[0] + f1[1] * f1[1] + f1[2] * f1[2];
  const double a12 = -(f1[0] * f2[0] + f1[1] * f2[1] + f1[2] * f2[2]);
  const double a22 = f2[0] * f2[0] + f2[1] * f2[1] + f2[2] * f2[2];
  const double b1 = d12[0] * f1[0] + d12[1] * f1[1] + d12[2] * f1[2];
  const double b2 = -(d12[0] * f2[0] + d12[1] * f2[1] + d12[2] * f2[2]);
  const double det = a11 * a22 - a12 * a12;
  const double t = (b1 * a22 - a12 * b2) / det;
  wit.point = std::array<double, 3>{r[0][0] + t * f1[0], r[0][1] + t * f1[1], r[0][2] + t * f1[2]};
}

}  // namespace

force_closure_result force_closure_of(const prepared& pr, bool* cone_is_zero) {
  force_closure_result out;
  if (cone_is_zero) *cone_is_zero = false;
  if (!pr.all_sectors_exist()) return out;
  // The closed cone {a : G a >= 0} is pointed (G has rank 3: G a = 0 forces
  // every f_i onto two independent directions, so f = 0 and a = 0), so every
  // extreme ray is +-(g_m x g_n) for two rows.  The open cone {G a > 0} is
  // non-empty iff the sum of all admissible such candidates satisfies it.
  // The rows once in the filter, and per pair its cross product: the quick
  // value of row_against_ray.
  std::optional<sign_oracle::upward_scope> upward;  // the decision's signs; ended before the approximations
  upward.emplace(pr.signs());
  const bool filter = pr.filter_ok();
  const frame<filtered>& ff = pr.filter_frame();
  const six_rows<filtered> gr = filter ? internal_force_rows(ff) : six_rows<filtered>{};
  rows_cache rows{make_rows{}};
  std::vector<ray_of_cone> kept;
  kept.reserve(15);
  tie_record candidates;
  // Each sign is det(g_p, g_m, g_n), one determinant for three of the pairs:
  // one found exactly 0 is 0 for the other two (with the exact tie level any
  // evaluation of a zero has), not evaluated again.  Bit a * 36 + b * 6 + c
  // for the rows a < b < c.
  std::bitset<216> zero_det;
  auto triple = [](int p, int m, int n) {  // m < n
    const int a = std::min(p, m), c = std::max(p, n), b = p + m + n - a - c;
    return static_cast<std::size_t>(a * 36 + b * 6 + c);
  };
  for (int m = 0; m < 6; ++m)
    for (int n = m + 1; n < 6; ++n) {
      const row3<filtered> c = filter ? cross3(gr[m], gr[n]) : row3<filtered>{};
      bool nonneg = true, nonpos = true, nonzero = false;
      for (int p = 0; p < 6 && (nonneg || nonpos); ++p) {
        if (p == m || p == n) continue;
        using pred = row_against_ray<rows_cache>;
        const std::size_t t = triple(p, m, n);
        const int s = candidates(zero_det[t] ? certified_sign::proved(0, true)
                                             : pr.sign(pred{p, m, n, &rows}, pred::eval(gr[p], c)));
        if (s == 0) zero_det[t] = true;
        nonneg = nonneg && s >= 0;
        nonpos = nonpos && s <= 0;
        nonzero = nonzero || s != 0;
      }
      if (!nonzero) continue;  // g_m || g_n (the candidate is 0) or a degenerate pair
      if (nonneg) kept.push_back({m, n, +1});
      else if (nonpos) kept.push_back({m, n, -1});
    }
  if (kept.empty()) {
    if (cone_is_zero) *cone_is_zero = true;
    out.decision_tie = candidates.level();
    return out;
  }
  // Decisive: the six signs of G w (w certifies feasibility when all are
  // positive, and a non-positive one shows infeasibility).
  tie_record decisive;
  const std::array<long, 3> exponent = direction_exponents(pr);
  const row3<filtered> w_f = filter ? witness(ff, kept, exponent) : row3<filtered>{};
  witness_cache wc{make_witness{&kept, exponent}};
  for (int p = 0; p < 6; ++p) {
    const int s = decisive(pr.sign(row_against_witness<rows_cache, witness_cache>{p, &rows, &wc}, dot3(gr[p], w_f)));
    if (s <= 0) {
      out.decision_tie = decisive.level();
      return out;
    }
  }
  out.force_closure = true;
  out.decision_tie = decisive.level();
  upward.reset();

  // The witness.  First the sum of the kept extreme rays of the normalised
  // rows g_r / |g_r| (an interior point that depends neither on how the
  // frame scales each direction nor on the input's scale, so the printed
  // forces are the same at any scale up to rounding), in doubles from the
  // interval frame's midpoints, taken as exact: it is the witness when
  // G a > 0 holds for it exactly and its printed forces pass the cone check.
  // Otherwise (near ties) the exact w: its filter (or interval) value, then
  // its exact value rounded.  The lines of action are those of the witness
  // printed.
  internal_force_witness wit;
  // The positions as doubles; beyond 2^+-1000 scaled first by one power of
  // two 2^-shift (exactly), which scales every force alike: the unit forces
  // are the same, the coefficients are scaled back.
  long shift = 0;
  const std::array<std::array<double, 3>, 3> r = positions_in_range(pr, shift);
  std::array<std::optional<std::vector<std::array<mpz_class, 3>>>, 3> facets;  // pyramids', once
  auto inside = [&](const std::array<std::array<double, 3>, 3>& x) {
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (!strictly_inside(pr, i, x[ui], facets[ui])) return false;
    }
    return true;
  };
  std::array<std::array<double, 3>, 3> f;
  // The canonical witness on the grid 2^-32 (its rows mostly from the
  // interval frame), then, when that one fails the checks (a narrow cone of
  // internal forces), on the grid 2^-52 (its rows from MPFR): the same
  // doubles at any scale either way.
  std::array<double, 3> a{};
  std::optional<fixed_witness_cache> fixed;
  row3<filtered> a_f{};
  bool canonical = false, nearest = false;
  std::array<double, 3> nearest_coefficients{};
  for (const int bits : {32, 52}) {
    a = canonical_witness(pr, kept, bits);
    fixed.emplace(make_fixed_witness{a});
    canonical = std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
    if (canonical) {
      if (filter) a_f = fixed->of(ff);
      for (int p = 0; p < 6 && canonical; ++p)
        canonical = pr.sign(row_against_witness<rows_cache, fixed_witness_cache>{p, &rows, &*fixed}, dot3(gr[p], a_f))
                        .value > 0;
    }
    if (canonical) {
      // The forces and coefficients nearest to the exact ones of a (the same
      // doubles at any input scale); the doubles' own arithmetic when the
      // balls cannot show them or they miss a cone.
      nearest = nearest_unit_forces(pr, a, f, nearest_coefficients) && inside(f);
      if (!nearest) unit_forces(r, a, f);
      canonical = nearest || inside(f);
    }
    if (canonical) break;
  }
  // The printed witness: its forces, its coefficients on the input's scale,
  // its lines of action (`cache`, `quick`: the witness in every frame).
  auto finish = [&](auto& cache, const row3<filtered>& quick) {
    wit.forces = f;
    wit.coefficients = a;
    for (double& x : wit.coefficients) x = std::ldexp(x, static_cast<int>(-shift));
    if (nearest) wit.coefficients = nearest_coefficients;  // on the input's scale already
    lines_of(pr, cache, quick, r, f, wit);
    out.witness = wit;
    return out;
  };
  if (canonical) {
    wit.forces_inside = true;
    return finish(*fixed, a_f);
  }
  if (filter) {  // the filter's value of w (the interval frame's scale)
    for (int t = 0; t < 3; ++t) a[t] = w_f[t].v();
  } else {
    CGAL::Protect_FPU_rounding<true> guard;
    const auto w = witness(pr.interval_frame(), kept, exponent);
    for (int t = 0; t < 3; ++t) a[t] = midpoint(w[t]);
  }
  wit.forces_inside = false;
  if (std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2])) {
    unit_forces(r, a, f);
    wit.forces_inside = inside(f);
  }
  if (wit.forces_inside) return finish(wc, w_f);
  // The exact witness rounded to doubles: the scaled frames' w (that of the
  // cascade), then the exact frame's own sum of the same rays (another
  // interior point, the terms unscaled), whose printed doubles then carry
  // the lines of action themselves (as the first witness's do).
  for (const bool own : {false, true}) {
    const auto w = witness(pr.exact_frame(), kept, own ? std::array<long, 3>{} : exponent);
    for (int t = 0; t < 3; ++t) {
      const auto e = enclose(w[t]);
      a[t] = 0.5 * e.inf() + 0.5 * e.sup();
    }
    if (!(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]))) continue;
    unit_forces(r, a, f);
    wit.forces_inside = inside(f);
    if (!wit.forces_inside) continue;
    if (!own) return finish(wc, w_f);
    fixed_witness_cache printed{make_fixed_witness{a}};
    return finish(printed, filter ? printed.of(ff) : row3<filtered>{});
  }
  return finish(wc, w_f);  // forces null: the lines of the cascade's w
}

}  // namespace detail

force_closure_result decide_force_closure(const grasp& g) {
  const detail::nearest_everywhere nearest;  // as judge(): the same doubles in every mode
  return detail::force_closure_of(detail::prepared(g));
}

}  // namespace concur
