// The certified double filter (field.hpp `filtered`): every sign it claims is
// the exact sign, in every rounding mode, for any real in its inputs'
// intervals; and a judgment is the same with the filter as without it.
#include <gtest/gtest.h>

#include <CGAL/gmpxx.h>

#include <array>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include <concur/generate.hpp>

#include "internals.hpp"
#include "support.hpp"

using namespace concur::detail;
using concur::test::proved;

namespace {

int exact_sign(const mpq_class& x) { return sgn(x); }

/// An input of the filter: an interval and the filter's view of it, built
/// with rounding upward as prepared does.
struct input {
  double lo, hi;
  filtered f;
  bool ok = true;
};

input make_input(double lo, double hi) {
  input in{lo, hi, {}};
  CGAL::Protect_FPU_rounding<true> upward;
  in.f = filter_input(interval(lo, hi), in.ok);
  return in;
}

/// Random intervals of every sort the frames produce: points, widths from
/// 2^-60 to 2^-40 of the value (so some exceed the inputs' 2^-44), values down
/// to 2^-80 (below the filter's 2^-60 floor), zeros, intervals about zero.
input random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mant(0.5, 1);
  std::uniform_int_distribution<int> expo(-80, 2), pick(0, 9), wexp(-60, -40);
  const int kind = pick(rng);
  if (kind == 0) return make_input(0, 0);
  double c = std::ldexp(mant(rng), expo(rng));
  if (pick(rng) < 5) c = -c;
  if (kind <= 3) return make_input(c, c);
  const double w = std::ldexp(std::fabs(c), wexp(rng));
  if (kind == 9) return make_input(-w, w);  // straddles zero
  return make_input(std::nextafter(c - w, -HUGE_VAL), std::nextafter(c + w, HUGE_VAL));
}

using concur::test::rounding_modes;

}  // namespace

TEST(filter, claimed_signs_are_exact_for_every_real_in_the_inputs) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> coin(0, 1);
  const auto fs = concur::test::predicate_shapes<filtered>();
  const auto qs = concur::test::predicate_shapes<mpq_class>();
  int decided = 0, zeros = 0, open = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<input> in;
    for (int i = 0; i < 12; ++i) in.push_back(random_input(rng));
    // Near ties on purpose: x2 x3 = x0 x1 exactly for point inputs (a power
    // of two moved between the factors), then perturbed by an ulp half the time.
    if (trial % 3 == 0 && in[0].lo == in[0].hi && in[1].lo == in[1].hi) {
      const double a = std::ldexp(in[0].lo, 3), b = std::ldexp(in[1].lo, -3);
      in[2] = make_input(a, a);
      in[3] = coin(rng) ? make_input(b, b) : make_input(std::nextafter(b, 1.0), std::nextafter(b, 1.0));
    }
    std::vector<filtered> f;
    for (const input& x : in) {
      ASSERT_TRUE(x.ok);
      f.push_back(x.f);
    }
    // Exact values: both ends and the centre of every interval.
    std::vector<std::vector<mpq_class>> reals(3);
    for (const input& x : in) {
      reals[0].push_back(mpq_class(x.lo));
      reals[1].push_back(mpq_class(x.hi));
      reals[2].push_back(coin(rng) ? mpq_class(x.lo) : mpq_class(x.hi));
    }
    for (std::size_t k = 0; k < fs.size(); ++k) {
      const int mode = rounding_modes[trial % 4];
      std::fesetround(mode);
      const std::optional<int> proof = proved(filtered_sign(fs[k](f)));
      std::fesetround(FE_TONEAREST);
      if (!proof) {
        ++open;
        continue;
      }
      const int s = *proof;
      ++decided;
      zeros += s == 0;
      for (const auto& x : reals) ASSERT_EQ(exact_sign(qs[k](x)), s) << "trial " << trial << " shape " << k << " mode " << mode;
    }
  }
  // The test means something: most signs are claimed, some are left open,
  // and exact zeros are recognised.
  EXPECT_GT(decided, 40000);
  EXPECT_GT(open, 5000);
  EXPECT_GT(zeros, 2500);
  std::printf("claimed %d (%d zeros), left open %d\n", decided, zeros, open);
}

TEST(filter, inputs_bound_their_intervals) {
  std::mt19937_64 rng(3);
  const mpq_class eta = mpq_class(1) / (mpz_class(1) << 44);
  for (int trial = 0; trial < 20000; ++trial) {
    const input in = random_input(rng);
    ASSERT_TRUE(in.ok);
    const mpq_class v(in.f.v()), m(in.f.m());
    ASSERT_GE(m, abs(v));
    ASSERT_TRUE(in.f.m() == 0 || in.f.m() >= 0x1p-60) << in.f.m();
    for (const double end : {in.lo, in.hi}) ASSERT_LE(abs(mpq_class(end) - v), eta * m) << in.lo << " " << in.hi;
    if (in.lo == 0 && in.hi == 0) {
      EXPECT_EQ(in.f.m(), 0);
      EXPECT_EQ(in.f.e, 0);  // exact: no error to count
    }
  }
  bool ok = true;
  CGAL::Protect_FPU_rounding<true> upward;
  filter_input(interval(1.0, HUGE_VAL), ok);
  EXPECT_FALSE(ok);
}

TEST(filter, error_count_bounds_the_degree) {
  // 1^n is exactly 1, but past degree 15 the filter's bound no longer holds
  // (products could underflow), so it must not claim a sign.
  const input one = make_input(1, 1);
  filtered p = one.f;
  for (int n = 2; n <= 15; ++n) p = p * one.f;
  EXPECT_EQ(p.e, 15 * 64 + 2 * 14);
  EXPECT_EQ(proved(filtered_sign(p)), 1);
  p = p * one.f;
  EXPECT_EQ(proved(filtered_sign(p)), std::nullopt);
  // Exact constants count nothing.
  const filtered c(3, 3, 0);
  EXPECT_EQ((c * c - c * c).e, 3);
  EXPECT_EQ(proved(filtered_sign(c * c - c * c)), std::nullopt);  // 9 - 9: exact, but m = 18 claims no zero
  EXPECT_EQ(proved(filtered_sign(filtered{} * c)), 0);  // m = 0: exactly zero
}

TEST(filter, tiny_and_huge_values_decide_nothing_wrong) {
  // Products of inputs near the 2^-60 floor stay above the normal range, and
  // values below it become zero with a magnitude that covers them.
  const input tiny = make_input(0x1p-70, 0x1p-70), small = make_input(0x1p-59, 0x1p-59);
  EXPECT_EQ(tiny.f.v(), 0);
  EXPECT_GE(tiny.f.m(), 0x1p-16);
  EXPECT_EQ(proved(filtered_sign(tiny.f)), std::nullopt);  // 2^-70 is positive, but below what the filter resolves
  filtered p = small.f;
  for (int n = 2; n <= 15; ++n) p = p * small.f;  // 2^-885
  EXPECT_EQ(proved(filtered_sign(p)), 1);
  EXPECT_EQ(proved(filtered_sign(p - p)), std::nullopt);
  const filtered huge(0x1p1000, 0x1p1000, 64);
  EXPECT_EQ(proved(filtered_sign(huge * huge)), std::nullopt);  // m overflows: nothing is claimed
}

namespace {

/// Grasps of every sort for judging: random doubles at many scales, the
/// generator's exactly degenerate and near-degenerate ones (rationals: the
/// integer setup), and planar ones with rational directions.
std::vector<concur::grasp> judged_grasps() {
  std::vector<concur::grasp> out;
  std::mt19937_64 rng(23);
  concur::test::add_random_double_grasps(out, 300, rng, 30);
  for (concur::generate_kind k : {concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const auto& g : concur::generate(k, 150, 9)) out.push_back(g);
  concur::test::random_grasps gen(31);
  for (int t = 0; t < 100; ++t) out.push_back(gen.planar_degenerate());
  return out;
}

}  // namespace

TEST(filter, judgments_are_the_same_without_it) {
  int judged = 0, exact_ties = 0;
  for (const auto& g : judged_grasps()) {
    const prepared with(g), without(g, true, false);
    ASSERT_TRUE(with.filter_ok() || !with.all_sectors_exist());
    ASSERT_FALSE(without.filter_ok());
    const auto ca = criterion_of(with), cb = criterion_of(without);
    ASSERT_EQ(ca.verdict, cb.verdict);
    ASSERT_EQ(ca.failed_step, cb.failed_step);
    ASSERT_EQ(ca.permutations.size(), cb.permutations.size());
    for (std::size_t t = 0; t < ca.permutations.size(); ++t) {
      const auto &a = ca.permutations[t], &b = cb.permutations[t];
      ASSERT_EQ(a.points.size(), b.points.size());
      for (std::size_t q = 0; q < a.points.size(); ++q) EXPECT_EQ(a.points[q].against_k, b.points[q].against_k);
      // Exact zeros are found whichever stage proves them.
      EXPECT_EQ(a.tie == concur::tie_level::exact, b.tie == concur::tie_level::exact);
      exact_ties += a.tie == concur::tie_level::exact;
    }
    const auto pa = polygons_of(with, ca, regions_of(with), false), pb = polygons_of(without, cb, regions_of(without), false);
    for (const bool eq : {false, true}) {
      const auto& a = eq ? pa.equilibrium : pa.concurrent;
      const auto& b = eq ? pb.equilibrium : pb.concurrent;
      ASSERT_EQ(a.kind, b.kind);
      ASSERT_EQ(a.bounded, b.bounded);
      ASSERT_EQ(a.vertices.size(), b.vertices.size());
      for (std::size_t v = 0; v < a.vertices.size(); ++v)
        for (int d = 0; d < 3; ++d) EXPECT_EQ(a.vertices[v][d], b.vertices[v][d]);  // the same exact vertices, the same approximations
    }
    EXPECT_EQ(pa.cross_check.agree, pb.cross_check.agree);
    EXPECT_EQ(pa.cross_check.reason, pb.cross_check.reason);
    const auto fa = force_closure_of(with), fb = force_closure_of(without);
    ASSERT_EQ(fa.force_closure, fb.force_closure);
    ASSERT_EQ(fa.witness.has_value(), fb.witness.has_value());
    if (fa.witness) {
      EXPECT_EQ(fa.witness->meet, fb.witness->meet);
      EXPECT_EQ(fa.witness->point_in_triangle, fb.witness->point_in_triangle);
    }
    ++judged;
  }
  EXPECT_GE(judged, 700);
  EXPECT_GT(exact_ties, 100);
}

namespace {

/// The exact test inside_circular_by_filter decides: f.n > 0 and
/// |f|^2 |n|^2 < (1 + mu^2) (f.n)^2, in rationals.
bool exactly_inside(const std::array<mpq_class, 3>& n, const mpq_class& mu, const std::array<double, 3>& f) {
  const std::array<mpq_class, 3> q = {mpq_class(f[0]), mpq_class(f[1]), mpq_class(f[2])};
  const mpq_class fn = q[0] * n[0] + q[1] * n[1] + q[2] * n[2];
  const mpq_class ff = q[0] * q[0] + q[1] * q[1] + q[2] * q[2], nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  return sgn(fn) > 0 && ff * nn < (1 + mu * mu) * fn * fn;
}

}  // namespace

TEST(filter, circular_cone_membership_is_the_exact_one_in_every_rounding_mode) {
  // The witness check's first stage (forces.cpp).  Normals and coefficients
  // come as exact doubles or as rationals rounded toward zero (its two
  // callers); forces on and near the cone's boundary (unit axis n^, a unit
  // t^ across it, f = n^ + tan(psi) (1 + eps) t^ in doubles), well inside
  // and outside, zero, with subnormal or zero components, at scales 2^+-600.
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(-1, 1), angle(0.05, 1.5);
  std::uniform_int_distribution<int> pick(0, 9), expo(-600, 600), small_int(1, 1000);
  int decided = 0, open = 0, near_open = 0, near_total = 0, insides = 0, random_open = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    // The normal: doubles, or rationals p/q rounded toward zero.
    std::array<mpq_class, 3> n_exact;
    std::array<double, 3> n_d;
    const bool rational_normal = trial % 2 == 1;
    for (std::size_t d = 0; d < 3; ++d) {
      if (pick(rng) == 0) {
        n_exact[d] = 0;
      } else if (rational_normal) {
        n_exact[d] = mpq_class(small_int(rng) * (pick(rng) < 5 ? -1 : 1), small_int(rng));
        n_exact[d].canonicalize();
      } else {
        n_exact[d] = mpq_class(std::ldexp(unit(rng), expo(rng) / 20));
      }
    }
    if (sgn(n_exact[0]) == 0 && sgn(n_exact[1]) == 0 && sgn(n_exact[2]) == 0) n_exact[2] = 1;
    for (std::size_t d = 0; d < 3; ++d) n_d[d] = n_exact[d].get_d();  // exact, or toward zero
    // mu: an exact double from 2^-70 to 2^40, or a rational rounded toward zero.
    mpq_class mu_exact = pick(rng) < 5 ? mpq_class(std::ldexp(std::fabs(unit(rng)) + 0x1p-30, expo(rng) / 11))
                                       : mpq_class(small_int(rng), small_int(rng));
    mu_exact.canonicalize();
    const double mu_d = mu_exact.get_d();
    // The force.
    std::array<double, 3> f{};
    const int kind = pick(rng);
    const bool near = kind < 6;
    if (near) {
      const double nl = std::hypot(n_d[0], n_d[1], n_d[2]);
      std::array<double, 3> a = {n_d[0] / nl, n_d[1] / nl, n_d[2] / nl};
      std::array<double, 3> r = {unit(rng), unit(rng), unit(rng)};
      const double along = r[0] * a[0] + r[1] * a[1] + r[2] * a[2];
      std::array<double, 3> t = {r[0] - along * a[0], r[1] - along * a[1], r[2] - along * a[2]};
      const double tl = std::hypot(t[0], t[1], t[2]);
      const double eps = kind < 3 ? 0.0 : std::ldexp(unit(rng), -20 - pick(rng) * 3);
      const double k = mu_d * (1 + eps);
      for (std::size_t d = 0; d < 3; ++d) f[d] = a[d] + k * t[d] / tl;
    } else if (kind < 8) {
      for (double& x : f) x = unit(rng);
    } else if (kind == 8) {
      f = {0x1p-1074, 0, 0};
      f[static_cast<std::size_t>(trial % 3)] = n_d[static_cast<std::size_t>(trial % 3)] >= 0 ? 1 : -1;
    }  // kind 9: f = 0
    if (pick(rng) == 0) {
      const int e = expo(rng);
      for (double& x : f) x = std::ldexp(x, e);
    }
    const bool truth = exactly_inside(n_exact, mu_exact, f);
    insides += truth;
    near_total += near;
    for (const int mode : rounding_modes) {
      std::fesetround(mode);
      const int s = inside_circular_by_filter(n_d, mu_d, f);
      std::fesetround(FE_TONEAREST);
      if (s == 0) {
        ++open;
        random_open += kind == 6 || kind == 7;
        near_open += near;
        continue;
      }
      ++decided;
      ASSERT_EQ(s > 0, truth) << "trial " << trial << " mode " << mode;
    }
  }
  // Most are decided; forces within double resolution of the boundary are
  // left to the next stage; both verdicts occur.
  const int far_total = 4 * (40000 - near_total), far_open = open - near_open;
  EXPECT_EQ(random_open, 0);  // random forces are all decided
  EXPECT_LT(far_open, far_total / 50);  // (the open ones: a subnormal component carrying f.n)
  EXPECT_GT(near_open, 1000);
  EXPECT_GT(decided - (far_total - far_open), 10000);  // and many near it, 2^-20 to 2^-35 away
  EXPECT_GT(insides, 8000);
  EXPECT_LT(insides, 32000);
  std::printf("decided %d, left open %d (near the boundary: %d of %d forces)\n", decided, open, near_open, 4 * near_total);
}

TEST(filter, circular_cone_membership_on_hand_derived_cases) {
  // n = (0, 0, 1), mu = 3/4 (rounded toward zero: not exact) and 1/2 (exact).
  const std::array<double, 3> n = {0, 0, 1};
  const double three_quarters = mpq_class(3, 4).get_d();
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {0, 0, 1}), 1);
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {0, 0, -1}), -1);
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {1, 0, 0}), -1);     // f.n = 0
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {0, 0, 0}), -1);     // f = 0
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {0.7, 0, 1}), 1);    // tan 0.7 < 3/4
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {0.8, 0, 1}), -1);   // 0.8 > 3/4
  // (3, 4, 10) has |f x n| = 5 = (1/2) (f.n): on the boundary, not strictly inside.
  EXPECT_NE(inside_circular_by_filter(n, 0.5, {3, 4, 10}), 1);
  // Just inside and just outside by one ulp of the axial component.
  EXPECT_NE(inside_circular_by_filter(n, 0.5, {3, 4, std::nextafter(10.0, 0.0)}), 1);
  EXPECT_NE(inside_circular_by_filter(n, 0.5, {3, 4, std::nextafter(10.0, 20.0)}), -1);
  // Scales: the tests are homogeneous in f and in n.
  EXPECT_EQ(inside_circular_by_filter({0, 0, 0x1p900}, three_quarters, {0x1p-1000, 0, 0x1p-990}), 1);
  EXPECT_EQ(inside_circular_by_filter({0, 0, 0x1p-990}, three_quarters, {0x1p899, 0, 0x1p900}), 1);
  // A subnormal component against a unit one, and a tiny mu (2^-70, below
  // the filter's 2^-60 floor: its square cannot be told from 0).
  EXPECT_EQ(inside_circular_by_filter(n, three_quarters, {0x1p-1074, 0, 1}), 1);
  EXPECT_EQ(inside_circular_by_filter(n, 0x1p-70, {0x1p-10, 0, 1}), -1);
  EXPECT_EQ(inside_circular_by_filter(n, 0x1p-70, {0, 0, 1}), 0);
  // A huge mu: (1 + mu^2) overflows the filter's range, nothing is claimed.
  EXPECT_EQ(inside_circular_by_filter(n, 0x1p600, {1, 0, 1}), 0);
}
