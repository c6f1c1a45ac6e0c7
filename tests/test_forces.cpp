// Force closure: hand-built cases, numerical verification of every witness,
// and an independent second method (Fourier-Motzkin elimination of the six
// strict inequalities, exact over Q when the directions are rational, in long
// double on generic random grasps).
#include <concur/criterion.hpp>
#include <concur/forces.hpp>
#include <concur/generate.hpp>
#include <concur/judge.hpp>
#include <gtest/gtest.h>
#include <cstdio>
#include <random>
#include <mpfr.h>

#include <cmath>
#include <vector>

#include "internals.hpp"
#include "support.hpp"

using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

/// Is {a : rows a > 0} non-empty?  Strict homogeneous Fourier-Motzkin.
/// For floating T, `unsure` is set when a coefficient is too small to classify.
template <class T>
bool fm_feasible(std::vector<std::vector<T>> rows, bool& unsure) {
  auto zero = [&](const T& c, const std::vector<T>& r) {
    if constexpr (std::is_floating_point_v<T>) {
      T m = 0;
      for (const T& x : r) m = std::max(m, std::abs(x));
      if (std::abs(c) <= 1e-11L * m && c != 0) unsure = true;
      return std::abs(c) <= 1e-11L * m;
    } else {
      return sgn(c) == 0;
    }
  };
  const std::size_t nv = rows.empty() ? 0 : rows[0].size();
  for (std::size_t v = nv; v-- > 0;) {
    std::vector<std::vector<T>> pos, neg, next;
    for (auto& r : rows) {
      if (zero(r[v], r)) next.push_back(r);
      else if (r[v] > 0) pos.push_back(r);
      else neg.push_back(r);
    }
    for (const auto& p : pos)
      for (const auto& n : neg) {
        std::vector<T> c(nv);
        for (std::size_t t = 0; t < nv; ++t) c[t] = p[t] * (-n[v]) + n[t] * p[v];
        c[v] = 0;
        if constexpr (std::is_floating_point_v<T>) {  // keep magnitudes tame
          T m = 0;
          for (const T& x : c) m = std::max(m, std::abs(x));
          if (m > 0)
            for (T& x : c) x /= m;
        }
        next.push_back(c);
      }
    for (auto& r : next) {
      bool all_zero = true;
      for (std::size_t t = 0; t < v; ++t) all_zero = all_zero && zero(r[t], r);
      if (all_zero) return false;  // 0 > 0
    }
    rows = std::move(next);
  }
  return rows.empty();
}

/// Rows of the six inequalities from 2D contact data (plane z = 0).
template <class T>
std::vector<std::vector<T>> planar_rows(const std::array<std::array<T, 2>, 3>& r,
                                        const std::array<std::array<std::array<T, 2>, 2>, 3>& d) {
  auto cr = [](const std::array<T, 2>& a, const std::array<T, 2>& b) -> T { return a[0] * b[1] - a[1] * b[0]; };
  auto sub = [](const std::array<T, 2>& a, const std::array<T, 2>& b) { return std::array<T, 2>{a[0] - b[0], a[1] - b[1]}; };
  const auto e12 = sub(r[1], r[0]), e13 = sub(r[2], r[0]), e23 = sub(r[2], r[1]);
  // f_i = sum_t a_t E_it with E as below.
  using v = std::array<T, 2>;
  const v zero = {T(0), T(0)}, m12 = {-e12[0], -e12[1]}, m13 = {-e13[0], -e13[1]}, m23 = {-e23[0], -e23[1]};
  const std::array<std::array<v, 3>, 3> basis = {
      std::array<v, 3>{e12, e13, zero}, std::array<v, 3>{m12, zero, e23}, std::array<v, 3>{zero, m13, m23}};
  std::vector<std::vector<T>> rows;
  for (int i = 0; i < 3; ++i) {
    std::vector<T> lo(3), hi(3);
    for (int t = 0; t < 3; ++t) {
      lo[t] = cr(d[i][0], basis[i][t]);  // cross(d-, f) > 0
      hi[t] = cr(basis[i][t], d[i][1]);  // cross(f, d+) > 0
    }
    rows.push_back(lo);
    rows.push_back(hi);
  }
  return rows;
}

/// Checks a witness numerically: each force strictly inside its 3D friction
/// cone and in the contact plane, the three balancing in force and moment.
void verify_witness(const concur::grasp& g, const concur::internal_force_witness& w) {
  std::array<std::array<double, 3>, 3> r, n;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      r[i][d] = g[i].position[d].get_d();
      n[i][d] = g[i].inward_normal[d].get_d();
    }
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  auto crs = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  std::array<double, 3> sum{}, moment{};
  for (int i = 0; i < 3; ++i) {
    const auto& f = w.forces[i];
    const double mu = g.friction_coefficient(i).get_d();
    const double fn = dot(f, n[i]);
    EXPECT_GT(fn, 0) << "force " << i << " not compressive";
    EXPECT_GT(fn * fn * (1 + mu * mu), dot(f, f) * dot(n[i], n[i])) << "force " << i << " outside its cone";
    const auto m = crs(r[i], f);
    for (int d = 0; d < 3; ++d) {
      sum[d] += f[d];
      moment[d] += m[d];
    }
  }
  double scale = 1;
  for (const auto& p : r) scale = std::max({scale, std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(sum[d], 0, 1e-12);
    EXPECT_NEAR(moment[d], 0, 1e-12 * scale);
  }
}

}  // namespace

TEST(forces, three_point_bending_is_force_closure_with_an_empty_polygon) {
  // A beam: two fingers on top at (+-2, 1) pushing down, one underneath at
  // (0, -1) pushing up; mu = 1/2.  S2, S3 (downward, slope 2) only meet below
  // y = -3, where the upward S1 is absent: the concurrent polygon is empty and
  // the criterion fails.  Yet the forces (0, 2), (0, -1), (0, -1) balance.
  const concur::grasp g({planar(0, -1, 0, 1), planar(2, 1, 0, -1), planar(-2, 1, 0, -1)}, q(1, 2));
  const auto j = concur::judge(g);
  EXPECT_FALSE(j.criterion.verdict);
  EXPECT_EQ(j.polygons.concurrent.kind, concur::polygon_kind::empty);
  ASSERT_TRUE(j.forces.force_closure);
  ASSERT_TRUE(j.forces.witness.has_value());
  verify_witness(g, *j.forces.witness);
  // The witness is well inside: its lines meet far below, outside the triangle.
  ASSERT_TRUE(j.forces.witness->point_in_triangle.has_value());
  EXPECT_FALSE(*j.forces.witness->point_in_triangle);
}

TEST(forces, polygon_outside_the_triangle_is_not_force_closure) {
  // All normals (0, 1), mu = 1 at (0,0), (4,0), (2,1): the sectors meet in
  // y >= max(|x|, |x - 4|, 1 + |x - 2|) >= 2, above the triangle; every
  // admissible force has a positive y component, so none balance.
  const concur::grasp g({planar(0, 0, 0, 1), planar(4, 0, 0, 1), planar(2, 1, 0, 1)}, q(1));
  const auto j = concur::judge(g);
  EXPECT_TRUE(j.exists());                                                    // the polygon exists ...
  EXPECT_EQ(j.polygons.equilibrium.kind, concur::polygon_kind::empty);       // ... outside the triangle
  EXPECT_FALSE(j.forces.force_closure);
  EXPECT_FALSE(concur::decide_force_closure(g).force_closure);
  EXPECT_FALSE(concur::decide_force_closure(g).witness.has_value());
}

TEST(forces, tangent_or_missing_sector_is_never_force_closure) {
  const concur::grasp g({concur::contact{{0, 0, 0}, {4, 0, 3}, std::nullopt}, planar(4, 0, -1, 1), planar(2, 4, 0, -1)},
                        q(3, 4));
  EXPECT_FALSE(concur::decide_force_closure(g).force_closure);
  // The same grasp with the first contact's mu a hair larger has a sector.
  const concur::grasp h({concur::contact{{0, 0, 0}, {4, 0, 3}, q(3, 4) + q(1, 1000000)}, planar(4, 0, -1, 1),
                         planar(2, 4, 0, -1)},
                        q(3, 4));
  EXPECT_TRUE(concur::frictional_sectors(h)[0].exists);
}

TEST(forces, the_meeting_point_lies_on_all_three_lines_of_action) {
  // The square grasp: S1 = first quadrant at (0,0), S2 = {x <= 4, y >= 0} at
  // (4,0), S3 downward at (2,4).  By the mirror symmetry x -> 4 - x the witness
  // (a sum over a symmetric set of extreme rays) is symmetric, so its lines meet
  // on x = 2, inside the triangle.
  const concur::grasp g({planar(0, 0, 1, 1), planar(4, 0, -1, 1), planar(2, 4, 0, -1)}, q(1));
  const auto w = *concur::decide_force_closure(g).witness;
  verify_witness(g, w);
  ASSERT_EQ(w.meet, concur::lines_meet::point);
  ASSERT_TRUE(w.point.has_value());
  EXPECT_NEAR((*w.point)[0], 2.0, 1e-12);
  EXPECT_TRUE(*w.point_in_triangle);
  const double r[3][2] = {{0, 0}, {4, 0}, {2, 4}};
  for (int i = 0; i < 3; ++i) {  // distance from the point to line i
    const double px = (*w.point)[0] - r[i][0], py = (*w.point)[1] - r[i][1];
    const double fx = w.forces[i][0], fy = w.forces[i][1];
    EXPECT_NEAR((px * fy - py * fx) / std::hypot(fx, fy), 0, 1e-12) << i;
  }
}

TEST(forces_property, exact_fourier_motzkin_agrees_on_rational_direction_grasps) {
  // Plane z = 0, in-plane normals, rational mu: d+- = n +- mu perp(n) exactly.
  concur::test::random_grasps gen(99);
  int fc = 0, not_fc = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::array<concur::contact, 3> cs;
    std::array<std::array<rational, 2>, 3> r;
    std::array<std::array<std::array<rational, 2>, 2>, 3> d;
    std::array<rational, 2> centroid{0, 0};
    for (int i = 0; i < 3; ++i) {
      r[i] = {gen.small(3, 2), gen.small(3, 2)};
      centroid[0] += r[i][0] / 3;
      centroid[1] += r[i][1] / 3;
    }
    const rational orient = (r[1][0] - r[0][0]) * (r[2][1] - r[0][1]) - (r[1][1] - r[0][1]) * (r[2][0] - r[0][0]);
    if (sgn(orient) <= 0) continue;  // keep K = +z so perp(n) is the in-plane quarter turn
    const rational mu = q(1 + static_cast<long>(gen.rng()() % 12), 8);
    for (int i = 0; i < 3; ++i) {
      std::array<rational, 2> n = {centroid[0] - r[i][0] + gen.small(1, 2), centroid[1] - r[i][1] + gen.small(1, 2)};
      if (sgn(n[0]) == 0 && sgn(n[1]) == 0) n[0] = 1;
      cs[i] = planar(r[i][0], r[i][1], n[0], n[1]);
      const std::array<rational, 2> perp = {-n[1], n[0]};
      d[i][0] = {n[0] - mu * perp[0], n[1] - mu * perp[1]};
      d[i][1] = {n[0] + mu * perp[0], n[1] + mu * perp[1]};
    }
    const concur::grasp g(cs, mu);
    bool unsure = false;
    const bool expected = fm_feasible(planar_rows(r, d), unsure);
    const auto got = concur::decide_force_closure(g);
    ASSERT_EQ(got.force_closure, expected) << "trial " << trial;
    if (got.force_closure) {
      ++fc;
      verify_witness(g, *got.witness);
    } else {
      ++not_fc;
    }
  }
  EXPECT_GT(fc, 50);
  EXPECT_GT(not_fc, 50);
}

TEST(forces_property, long_double_fourier_motzkin_agrees_on_generic_3d_grasps) {
  // Sector directions recomputed here from the spec with long double square
  // roots, projected to 2D with an orthonormal in-plane frame.
  concur::test::random_grasps gen(2024);
  int compared = 0, fc = 0;
  for (int trial = 0; trial < 2500; ++trial) {
    const concur::grasp g = gen.next();
    using L = long double;
    using v3 = std::array<L, 3>;
    auto get = [](const concur::vector_3& v) { return v3{v[0].get_d(), v[1].get_d(), v[2].get_d()}; };
    auto sub = [](v3 a, v3 b) { return v3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
    auto crs = [](v3 a, v3 b) { return v3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; };
    auto dot = [](v3 a, v3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const v3 r1 = get(g[0].position), r2 = get(g[1].position), r3 = get(g[2].position);
    const v3 k = crs(sub(r2, r1), sub(r3, r2));
    const L kn = std::sqrt(dot(k, k));
    const v3 u = sub(r2, r1);
    const L un = std::sqrt(dot(u, u));
    const v3 e1 = {u[0] / un, u[1] / un, u[2] / un};
    const v3 kh = {k[0] / kn, k[1] / kn, k[2] / kn};
    const v3 e2 = crs(kh, e1);
    auto to2 = [&](v3 x) { return std::array<L, 2>{dot(x, e1), dot(x, e2)}; };
    std::array<std::array<L, 2>, 3> r = {to2(sub(r1, r1)), to2(sub(r2, r1)), to2(sub(r3, r1))};
    std::array<std::array<std::array<L, 2>, 2>, 3> d;
    bool all = true;
    for (int i = 0; i < 3 && all; ++i) {
      const v3 n = get(g[i].inward_normal);
      const L mu = g.friction_coefficient(i).get_d();
      const v3 np = sub(n, v3{dot(n, kh) * kh[0], dot(n, kh) * kh[1], dot(n, kh) * kh[2]});
      const L npn = std::sqrt(dot(np, np));
      const L tan_delta = std::abs(dot(n, kh)) / npn;
      if (!(tan_delta < mu)) all = false;
      // cos psi = cos alpha / cos delta
      const L cos_psi = (1 / std::sqrt(1 + mu * mu)) / (1 / std::sqrt(1 + tan_delta * tan_delta));
      const L sin_psi = std::sqrt(std::max<L>(0, 1 - cos_psi * cos_psi));
      const auto s2 = to2(np);
      const std::array<L, 2> w2 = {-s2[1], s2[0]};
      d[i][0] = {cos_psi * s2[0] - sin_psi * w2[0], cos_psi * s2[1] - sin_psi * w2[1]};
      d[i][1] = {cos_psi * s2[0] + sin_psi * w2[0], cos_psi * s2[1] + sin_psi * w2[1]};
    }
    const auto got = concur::decide_force_closure(g);
    if (!all) {
      EXPECT_FALSE(got.force_closure);
      continue;
    }
    bool unsure = false;
    const bool expected = fm_feasible(planar_rows(r, d), unsure);
    if (unsure) continue;
    ++compared;
    EXPECT_EQ(got.force_closure, expected) << "trial " << trial;
    if (got.force_closure) {
      ++fc;
      verify_witness(g, *got.witness);
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(fc, 30);
}

// The printed witness (issue: certified approximations, item 2): each force,
// read as the exact value of its doubles, lies strictly inside its cone, and
// the largest has length 1 at any input scale.
namespace {

/// Independent of the library's check: |f x n|^2 < mu^2 (f.n)^2 and f.n > 0
/// over the exact values of the doubles.
bool inside_cone(const std::array<double, 3>& f, const concur::vector_3& n, const rational& mu) {
  const rational fx(f[0]), fy(f[1]), fz(f[2]);
  const rational fn = fx * n[0] + fy * n[1] + fz * n[2];
  const rational cx = fy * n[2] - fz * n[1], cy = fz * n[0] - fx * n[2], cz = fx * n[1] - fy * n[0];
  return fn > 0 && cx * cx + cy * cy + cz * cz < mu * mu * fn * fn;
}

using concur::test::scaled;

}  // namespace

TEST(forces, printed_witnesses_lie_strictly_inside_their_cones) {
  // The near tie of the issue: contact 2's normal 1e-40 from a tie.
  const concur::grasp near(
      {concur::contact{{q(-977, 75), q(256, 75), 0}, {1, q(-4, 15), q(1, 5)}, std::nullopt},
       concur::contact{{q(1, 3), q(8, 5), 0},
                       {q(-13, 15), rational(mpz_class("29999999999999999999999999999999999999997"),
                                             mpz_class("50000000000000000000000000000000000000000")),
                        0},
                       std::nullopt},
       concur::contact{{q(-91, 15), q(52, 15), 0}, {q(13, 15), q(-3, 5), 0}, std::nullopt}},
      q(1, 3));
  for (const bool boolean : {true, false}) {
    const auto j = concur::judge(near, concur::judge_settings{boolean});
    ASSERT_TRUE(j.forces.force_closure);
    ASSERT_TRUE(j.forces.witness.has_value());
    ASSERT_TRUE(j.forces.witness->forces_inside);
    for (int i = 0; i < 3; ++i)
      EXPECT_TRUE(inside_cone(j.forces.witness->forces[i], near[i].inward_normal, near.friction_coefficient(i))) << i;
  }
  // Generated corpora: every printed witness passes the independent check.
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const concur::grasp& g : concur::generate(kind, 300, 3)) {
      const auto j = concur::judge(g);
      if (!j.forces.witness) continue;
      if (!j.forces.witness->forces_inside) continue;  // said so, not printed
      for (int i = 0; i < 3; ++i)
        EXPECT_TRUE(inside_cone(j.forces.witness->forces[i], g[i].inward_normal, g.friction_coefficient(i)));
    }
}

TEST(forces, witness_is_unit_at_any_scale) {
  // The triangle (0,0), (4,0), (2,3), normals towards the inside, scaled by
  // 10^+-200 and 2^+-300: the largest printed force has length 1, every force
  // is strictly inside its cone, and the meeting point is finite (it was null
  // beyond ~1e154, and the forces ~1e-199 or ~1e201).  (That the witness is
  // the same at every scale is the next test but one.)
  const concur::grasp g({planar(0, 0, 1, 1), planar(4, 0, -1, 1), planar(2, 3, 0, -1)}, q(1, 2));
  mpz_class ten200, two300;
  mpz_ui_pow_ui(ten200.get_mpz_t(), 10, 200);
  mpz_ui_pow_ui(two300.get_mpz_t(), 2, 300);
  for (const rational& s : std::vector<rational>{rational(1), rational(ten200), rational(1) / rational(ten200),
                                                 rational(two300), rational(1) / rational(two300)}) {
    const concur::grasp h = scaled(g, s);
    const auto w = concur::judge(h).forces.witness;
    ASSERT_TRUE(w.has_value());
    ASSERT_TRUE(w->forces_inside);
    double largest = 0;
    for (int i = 0; i < 3; ++i) {
      largest = std::max(largest, std::hypot(w->forces[i][0], w->forces[i][1], w->forces[i][2]));
      EXPECT_TRUE(inside_cone(w->forces[i], h[i].inward_normal, h.friction_coefficient(i)));
    }
    EXPECT_NEAR(largest, 1.0, 1e-15) << s.get_d();
    ASSERT_TRUE(w->point.has_value());
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(std::isfinite((*w->point)[d])) << s.get_d();
    // The point is where the lines of action meet: inside the scaled triangle's plane z = 0 here.
    EXPECT_EQ((*w->point)[2], 0.0);
  }
}

// The printed witness balances to within its rounding (docs/cli.md,
// "internal_force"): with A = sum |a_t| of the witness's (normalised) edge
// coefficients and R = max |r_i| (max norm), the exact values of the
// printed doubles satisfy |sum f_i| <= 2^-49 (A R + 1) and
// |sum r_i x f_i| <= 2^-46 (A R^2 + R), componentwise, and the largest has
// length 1 to within 2^-48.  (Derivation: the forces are a_t times edges of
// the rounded positions, which cancel exactly in the force sum; each of the
// two products, the sum and the final division rounds once, unit 2^-53, and
// the positions' rounding moves each edge by at most 4 * 2^-53 R.)
TEST(forces, printed_witnesses_balance_to_within_their_rounding) {
  mpz_class two300, ten200;
  mpz_ui_pow_ui(two300.get_mpz_t(), 2, 300);
  mpz_ui_pow_ui(ten200.get_mpz_t(), 10, 200);
  int checked = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::near, concur::generate_kind::fc_tie})
    for (const concur::grasp& base : concur::generate(kind, 120, 9))
      for (const rational& s : std::vector<rational>{rational(1), rational(two300), rational(1) / rational(two300),
                                                   rational(ten200), rational(1) / rational(ten200)}) {
        const concur::grasp g = scaled(base, s);
        const auto j = concur::judge(g);
        if (!j.forces.witness || !j.forces.witness->forces_inside) continue;
        const auto& w = *j.forces.witness;
        rational A = 0, R = 0;
        for (double a : w.coefficients) A += abs(rational(a));
        for (int i = 0; i < 3; ++i)
          for (const rational& x : g[i].position) R = std::max(R, rational(abs(x)));
        std::array<rational, 3> force{0, 0, 0}, moment{0, 0, 0};
        rational longest = 0;
        for (int i = 0; i < 3; ++i) {
          const concur::vector_3 f = {rational(w.forces[i][0]), rational(w.forces[i][1]), rational(w.forces[i][2])};
          const concur::vector_3& r = g[i].position;
          longest = std::max(longest, rational(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
          for (int d = 0; d < 3; ++d) force[d] += f[d];
          moment[0] += r[1] * f[2] - r[2] * f[1];
          moment[1] += r[2] * f[0] - r[0] * f[2];
          moment[2] += r[0] * f[1] - r[1] * f[0];
        }
        const rational u49 = rational(1) / rational(mpz_class(1) << 49), u46 = rational(1) / rational(mpz_class(1) << 46),
                       u48 = rational(1) / rational(mpz_class(1) << 48);
        for (int d = 0; d < 3; ++d) {
          EXPECT_LE(abs(force[d]), u49 * (A * R + 1)) << static_cast<int>(kind) << " scale " << s.get_d();
          EXPECT_LE(abs(moment[d]), u46 * (A * R * R + R)) << static_cast<int>(kind) << " scale " << s.get_d();
        }
        EXPECT_LE(longest, (1 + u48) * (1 + u48));
        EXPECT_GE(longest, (1 - u48) * (1 - u48));
        ++checked;
      }
  EXPECT_GT(checked, 600);
}

// The printed witness does not depend on the input's scale (docs/cli.md):
// it is the sum of the kept extreme rays of the normalised rows, which
// scaling the positions leaves unchanged, and its forces are the doubles
// nearest to the exact normalised forces, so positions x 2^+-300, x
// 10^+-200, x 3 and x 10^-7 print the very same forces.  (Before, the
// rows' frame-dependent scales moved it by up to 0.35; until the fifteenth
// session the forces came from the positions' doubles, a few ulps apart.)
TEST(forces, printed_witness_is_the_same_at_every_scale) {
  mpz_class two300, ten200;
  mpz_ui_pow_ui(two300.get_mpz_t(), 2, 300);
  mpz_ui_pow_ui(ten200.get_mpz_t(), 10, 200);
  int compared = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const concur::grasp& base : concur::generate(kind, 150, 12)) {
      const auto w0 = concur::judge(base).forces.witness;
      if (!w0 || !w0->forces_inside) continue;
      for (const rational& s : std::vector<rational>{rational(two300), rational(1) / rational(two300),
                                                     rational(ten200), rational(1) / rational(ten200), rational(3),
                                                     rational(1, 10000000)}) {
        const auto w = concur::judge(scaled(base, s)).forces.witness;
        ASSERT_TRUE(w.has_value());
        ASSERT_TRUE(w->forces_inside);
        for (int i = 0; i < 3; ++i)
          for (int d = 0; d < 3; ++d) EXPECT_EQ(w->forces[i][d], w0->forces[i][d]) << static_cast<int>(kind) << " x" << s;
        ++compared;
      }
    }
  EXPECT_GT(compared, 900);
}

namespace {

/// The double nearest to sign * sqrt(q) (q >= 0 rational), by MPFR at 400
/// bits: the reference for nearest_unit_forces, which works in double-word
/// balls (a wrong answer would need the root within 2^-340 of a tie).
double nearest_signed_root(int sign, const mpq_class& q) {
  mpfr_t x;
  mpfr_init2(x, 400);
  mpfr_set_q(x, q.get_mpq_t(), MPFR_RNDN);
  mpfr_sqrt(x, x, MPFR_RNDN);
  const double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  return sign < 0 ? -d : d;
}

}  // namespace

TEST(forces, printed_forces_are_the_nearest_doubles_of_the_exact_ones) {
  // nearest_unit_forces against rationals: E_ij = R_j - R_i from the exact
  // positions, F_1 = a0 E12 + a1 E13, F_2 = -a0 E12 + a2 E23, F_3 = -a1 E13
  // - a2 E23, L^2 = max |F_i|^2 exactly, then each F_i,d / L and a_k / L as
  // the nearest double of a signed square root.  Random doubles and
  // generated rationals, at scales 1, 10^+-200 and 2^-300; random a; an
  // equilateral triangle with a = (1, 1, 1), whose three forces have one
  // length exactly; planar grasps (z shared: exact zeros).
  std::vector<concur::grasp> grasps;
  std::mt19937_64 rng(77);
  concur::test::add_random_double_grasps(grasps, 150, rng, 20);
  for (const auto kind : {concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const concur::grasp& g : concur::generate(kind, 100, 4)) grasps.push_back(g);
  mpz_class ten200, two300;
  mpz_ui_pow_ui(ten200.get_mpz_t(), 10, 200);
  mpz_ui_pow_ui(two300.get_mpz_t(), 2, 300);
  const std::size_t unscaled = grasps.size();
  for (std::size_t t = 0; t < unscaled; t += 3) {
    grasps.push_back(scaled(grasps[t], rational(ten200)));
    grasps.push_back(scaled(grasps[t], rational(1) / rational(ten200)));
    grasps.push_back(scaled(grasps[t], rational(1) / rational(two300)));
  }
  // An equilateral triangle in rationals: (0,0,0), (1,1,0), (1,0,1), edges
  // of length sqrt 2, normals towards its centroid (2/3, 1/3, 1/3).
  {
    const std::array<std::array<int, 3>, 3> tri = {{{0, 0, 0}, {1, 1, 0}, {1, 0, 1}}};
    const std::array<rational, 3> centroid = {rational(2, 3), rational(1, 3), rational(1, 3)};
    std::array<concur::contact, 3> c;
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t d = 0; d < 3; ++d) {
        c[i].position[d] = tri[i][d];
        c[i].inward_normal[d] = centroid[d] - tri[i][d];
      }
    grasps.push_back(concur::grasp(c, rational(1)));
  }
  // A planar grasp (every z = 1/3, shared): the forces' z must be exact zeros,
  // which the map's balls need not show.
  const std::size_t planar_index = grasps.size();
  {
    std::array<concur::contact, 3> c = {planar(0, 0, 3, 2), planar(4, 0, -3, 1), planar(1, 3, 0, -1)};
    for (auto& x : c) x.position[2] = rational(1, 3);
    grasps.push_back(concur::grasp(c, rational(1, 2)));
  }
  std::uniform_real_distribution<double> unit(-1, 1);
  int shown = 0, tried = 0, ties = 0;
  for (std::size_t t = 0; t < grasps.size(); ++t) {
    const concur::grasp& g = grasps[t];
    const concur::detail::prepared pr(g);
    const bool equilateral = t + 2 == grasps.size(), flat = t == planar_index;
    if (!pr.all_sectors_exist()) {
      ASSERT_FALSE(equilateral || flat);
      continue;
    }
    const std::array<double, 3> a = equilateral ? std::array<double, 3>{1, 1, 1}
                                                : std::array<double, 3>{unit(rng), unit(rng), unit(rng)};
    std::array<std::array<mpq_class, 3>, 3> e;  // e12, e13, e23
    for (std::size_t d = 0; d < 3; ++d) {
      e[0][d] = g[1].position[d] - g[0].position[d];
      e[1][d] = g[2].position[d] - g[0].position[d];
      e[2][d] = g[2].position[d] - g[1].position[d];
    }
    const mpq_class a0(a[0]), a1(a[1]), a2(a[2]);
    std::array<std::array<mpq_class, 3>, 3> F;
    std::array<mpq_class, 3> len2;
    for (std::size_t d = 0; d < 3; ++d) {
      F[0][d] = a0 * e[0][d] + a1 * e[1][d];
      F[1][d] = a2 * e[2][d] - a0 * e[0][d];
      F[2][d] = -a1 * e[1][d] - a2 * e[2][d];
    }
    for (std::size_t i = 0; i < 3; ++i) len2[i] = F[i][0] * F[i][0] + F[i][1] * F[i][1] + F[i][2] * F[i][2];
    const mpq_class l2 = std::max({len2[0], len2[1], len2[2]});
    if (equilateral) {
      ASSERT_EQ(len2[0], len2[1]);
      ASSERT_EQ(len2[1], len2[2]);
    }
    ties += len2[0] == len2[1] || len2[1] == len2[2] || len2[0] == len2[2];
    std::array<std::array<double, 3>, 3> f;
    std::array<double, 3> coefficients;
    ++tried;
    if (!concur::detail::nearest_unit_forces(pr, a, f, coefficients)) {
      EXPECT_FALSE(equilateral || flat) << t;
      continue;
    }
    ++shown;
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t d = 0; d < 3; ++d)
        ASSERT_EQ(f[i][d], nearest_signed_root(sgn(F[i][d]), F[i][d] * F[i][d] / l2)) << "grasp " << t << " force " << i;
    const std::array<mpq_class, 3> am = {a0, a1, a2};
    for (std::size_t k = 0; k < 3; ++k)
      ASSERT_EQ(coefficients[k], nearest_signed_root(sgn(am[k]), am[k] * am[k] / l2)) << "grasp " << t;
  }
  // The balls show the nearest doubles almost everywhere.
  EXPECT_GT(shown, tried * 95 / 100);
  EXPECT_GE(ties, 1);
  std::printf("nearest forces shown for %d of %d grasps (%d with two lengths equal)\n", shown, tried, ties);
}
