// The exact layer: signs of elements of Q(sqrt D1, sqrt D2, sqrt D3) against
// high-precision evaluation, exact zeros, dependent roots, non-finite filters.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <CGAL/gmpxx.h>

#include <cfenv>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <concur/generate.hpp>

#include "internals.hpp"
#include "support.hpp"

using namespace concur::detail;
using concur::test::proved;

namespace {

/// Sign of the value evaluated with `bits` of precision, or 2 if it is too
/// close to zero to trust (|v| < 2^-(bits/2)).
int mpfr_sign(const element& x, const std::array<mpz_class, 3>& d, int bits = 4000) {
  mpfr_t sum, term, root;
  mpfr_inits2(bits, sum, term, root, (mpfr_ptr)nullptr);
  mpfr_set_ui(sum, 0, MPFR_RNDN);
  for (int m = 0; m < 8; ++m) {
    if (!(x.used & (1u << m))) continue;
    const mpq_class c = static_cast<mpq_class>(x.c[m]);
    mpfr_set_q(term, c.get_mpq_t(), MPFR_RNDN);
    for (int k = 0; k < 3; ++k)
      if (m & (1 << k)) {
        mpfr_set_z(root, d[k].get_mpz_t(), MPFR_RNDN);
        mpfr_sqrt(root, root, MPFR_RNDN);
        mpfr_mul(term, term, root, MPFR_RNDN);
      }
    mpfr_add(sum, sum, term, MPFR_RNDN);
  }
  int s = mpfr_sgn(sum);
  if (s != 0 && mpfr_get_exp(sum) < -bits / 2) s = 2;
  mpfr_clears(sum, term, root, (mpfr_ptr)nullptr);
  return s == 0 ? 2 : (s > 0 ? 1 : -1);
}

element make(const radicands* r, std::array<long, 8> c) {
  element e;
  e.r = r;
  for (int m = 0; m < 8; ++m)
    if (c[m]) e.set(m, exact_int(c[m]));
  return e;
}

}  // namespace

TEST(exact_layer, random_elements_agree_with_4000_bit_evaluation) {
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<long> coef(-30, 30), rad(0, 40), pick(0, 3);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::array<mpz_class, 3> d = {rad(rng), rad(rng), rad(rng)};
    if (pick(rng) == 0) d[1] = d[0] * d[0] * 4;  // perfect-square-related roots
    if (pick(rng) == 0) d[2] = d[0] * d[1];      // sqrt D3 = sqrt D1 sqrt D2
    const radicands r(d);
    std::array<long, 8> c{};
    for (auto& x : c) x = pick(rng) == 0 ? 0 : coef(rng);
    // Square a random element and subtract a random one: mixes every monomial.
    const element a = make(&r, c);
    std::array<long, 8> c2{};
    for (auto& x : c2) x = coef(rng) * 50;
    const element x = a * a - make(&r, c2);
    const int expected = mpfr_sign(x, d);
    if (expected == 2) continue;  // exact zero or too close: covered below
    EXPECT_EQ(sign(x), expected) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 2500);
}

TEST(exact_layer, exact_zeros_with_dependent_roots) {
  // D = (2, 3, 6): sqrt2 sqrt3 - sqrt6 = 0, though no single coefficient is zero.
  const radicands r({2, 3, 6});
  EXPECT_EQ(sign(make(&r, {0, 0, 0, 1, -1, 0, 0, 0})), 0);
  EXPECT_EQ(sign(make(&r, {0, 0, 0, 1, -1, 0, 0, 1})), 1);  // + sqrt(2*3*6) = 6
  EXPECT_EQ(sign(make(&r, {-6, 0, 0, 0, 0, 0, 0, 1})), 0);  // sqrt2 sqrt3 sqrt6 - 6
  // A perfect square radicand: sqrt 9 - 3 = 0 and sqrt 9 - 3 - eps sqrt 2 terms.
  const radicands s({9, 2, 18});
  EXPECT_EQ(sign(make(&s, {-3, 1, 0, 0, 0, 0, 0, 0})), 0);
  EXPECT_EQ(sign(make(&s, {0, 0, 0, 0, 1, 0, 0, 0}) - make(&s, {0, 0, 0, 1, 0, 0, 0, 0})), 0);  // sqrt18 = sqrt9 sqrt2
  // (a + b sqrt2)(a - b sqrt2) - (a^2 - 2 b^2) = 0 computed through products.
  const radicands t({2, 5, 7});
  const element p = make(&t, {7, 3, 0, 0, 0, 0, 0, 0}), m = make(&t, {7, -3, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(sign(p * m - make(&t, {49 - 18, 0, 0, 0, 0, 0, 0, 0})), 0);
  // Zero radicand: sqrt 0 = 0.
  const radicands z({0, 5, 7});
  EXPECT_EQ(sign(make(&z, {0, 1000, 0, 0, 0, 0, 0, 0})), 0);
  EXPECT_EQ(sign(make(&z, {-1, 1000, 0, 0, 0, 0, 0, 0})), -1);
}

TEST(exact_layer, pell_near_ties_are_decided_exactly) {
  // p/q convergents of sqrt 2 with p^2 - 2 q^2 = (-1)^n: sign(p - q sqrt 2) = that sign,
  // and |p - q sqrt 2| < 1/(2q) is far below double resolution for large q.
  const radicands r({2, 3, 5});
  mpz_class p = 1, qq = 1;
  for (int n = 1; n < 120; ++n) {
    const mpz_class np = p + 2 * qq, nq = p + qq;
    p = np;
    qq = nq;
    element x;
    x.r = &r;
    x.set(0, to_exact(p));
    x.set(1, to_exact(mpz_class(-qq)));
    const int expected = sgn(p * p - 2 * qq * qq);
    ASSERT_EQ(sign(x), expected) << "n = " << n;
  }
}

TEST(exact_layer, non_finite_intervals_never_decide) {
  EXPECT_EQ(proved(interval_sign(interval(1.0, HUGE_VAL))), std::nullopt);
  EXPECT_EQ(proved(interval_sign(interval(-HUGE_VAL, -1.0))), std::nullopt);
  // 2^2000 + (1 - 2^2000) sqrt 1 = 1: its coefficients overflow every double.
  const radicands r({1, 2, 3});
  const mpz_class big = mpz_class(1) << 2000;
  element x;
  x.r = &r;
  x.set(0, to_exact(big));
  x.set(1, to_exact(mpz_class(1 - big)));
  EXPECT_EQ(sign(x), 1);
  x.set(1, to_exact(mpz_class(-big)));
  EXPECT_EQ(sign(x), 0);
}

TEST(exact_layer, interval_frame_agrees_with_exact_frame_on_random_grasps) {
  concur::test::random_grasps gen(7);
  int decided = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const concur::grasp g = gen.next();
    const prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const auto& fi = p.interval_frame();
    const auto& fe = p.exact_frame();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int x = 0; x < 2; ++x)
          for (int y = 0; y < 2; ++y) {
            std::optional<int> si;
            {
              CGAL::Protect_FPU_rounding<true> guard;
              si = proved(interval_sign(cross(fi.dir[i][x], fi.dir[j][y]) * cross(fi.apex[j] - fi.apex[i], fi.dir[i][x])));
            }
            const int se = sign(cross(fe.dir[i][x], fe.dir[j][y]) * cross(fe.apex[j] - fe.apex[i], fe.dir[i][x]));
            if (!si) continue;
            ++decided;
            EXPECT_EQ(*si, se);
          }
  }
  EXPECT_GT(decided, 1000);
}

TEST(exact_layer, interval_square_roots_are_cgals_without_a_mode_switch) {
  // sqrt_upward (field.hpp) against CGAL::sqrt, both in upward rounding:
  // the same two doubles on exact squares (odd 26-bit integers squared, at
  // every scale, and their neighbours), random doubles from subnormal to
  // huge, intervals reaching below zero, zero, and infinity.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint64_t> odd(1u << 24, (1u << 26) - 1);
  std::uniform_int_distribution<int> expo(-1074, 1023), scale(-480, 480);
  std::uniform_real_distribution<double> unit(0.5, 1);
  std::vector<double> xs = {0, 0x1p-1074, 0x1p-1073, 3 * 0x1p-1074, 0x1p-1022, DBL_MAX, 1, 2, 4, 0.25};
  for (int t = 0; t < 20000; ++t) {
    const double k = std::ldexp(static_cast<double>(odd(rng) | 1), scale(rng));
    const double sq = k * k;  // exact: 52 bits, the exponent within range
    xs.push_back(sq);
    xs.push_back(std::nextafter(sq, 0.0));
    xs.push_back(std::nextafter(sq, HUGE_VAL));
    xs.push_back(std::ldexp(unit(rng), expo(rng)));
  }
  int exact_roots = 0, inexact_roots = 0;
  CGAL::Protect_FPU_rounding<true> upward;
  for (std::size_t t = 0; t + 1 < xs.size(); ++t) {
    const double a = std::min(xs[t], xs[t + 1]), b = std::max(xs[t], xs[t + 1]);
    for (const interval x : {interval(a, b), interval(a, a), interval(-a, b), interval(b, HUGE_VAL)}) {
      const interval mine = sqrt_upward(x), cgal = CGAL::sqrt(x);
      ASSERT_EQ(mine.inf(), cgal.inf()) << x;
      ASSERT_EQ(mine.sup(), cgal.sup()) << x;
      ASSERT_EQ(std::signbit(mine.inf()), std::signbit(cgal.inf())) << x;
    }
    const interval p = sqrt_upward(interval(a, a));
    (p.inf() == p.sup() ? exact_roots : inexact_roots) += a > 0;
  }
  // Both branches were taken many times.
  EXPECT_GT(exact_roots, 5000);
  EXPECT_GT(inexact_roots, 30000);
}

TEST(exact_layer, gmp_integers_convert_with_their_sign) {
  // CGAL 5.5's Mpzf(mpz_class) drops the sign: to_exact must not.
  for (const char* z : {"-5", "0", "7", "-340282366920938463463374607431768211456", "18446744073709551616"}) {
    const mpz_class v(z);
    EXPECT_EQ(static_cast<mpq_class>(to_exact(v)), mpq_class(v)) << z;
  }
}

TEST(exact_layer, integer_enclosures_contain_the_value_and_are_tight) {
  // enclose(z, shift) must contain z 2^shift in every rounding mode, be the
  // tightest double interval for normal results (MPFR's directed roundings
  // of the exact value), and stay a narrow enclosure on overflow/underflow.
  std::mt19937_64 rng(11);
  mpfr_t t;
  mpfr_init2(t, 400);  // exact for |z| < 2^400
  auto check = [&](const mpz_class& z, long shift) {
    mpfr_set_z_2exp(t, z.get_mpz_t(), shift, MPFR_RNDN);
    const double down = mpfr_get_d(t, MPFR_RNDD), up = mpfr_get_d(t, MPFR_RNDU);
    for (const int mode : {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
      std::fesetround(mode);
      const auto [lo, hi] = enclose(z, shift);
      std::fesetround(FE_TONEAREST);
      ASSERT_TRUE(mpfr_cmp_d(t, lo) >= 0 && mpfr_cmp_d(t, hi) <= 0)
          << z << " 2^" << shift << " not in [" << lo << ", " << hi << "]";
      if (std::isnormal(down) && std::isnormal(up)) {
        EXPECT_EQ(lo, down) << z << " 2^" << shift;
        EXPECT_EQ(hi, up) << z << " 2^" << shift;
      } else if (std::isfinite(up) && std::isfinite(down)) {  // subnormal or zero: within a few steps
        EXPECT_LE(hi - lo, (up - down) + 4 * 4.9406564584124654e-324) << z << " 2^" << shift;
      } else {  // overflow: the largest double and infinity
        EXPECT_TRUE(std::isinf(lo) || std::isinf(hi)) << z << " 2^" << shift;
        EXPECT_EQ(std::isinf(lo) ? std::fabs(hi) : std::fabs(lo), std::numeric_limits<double>::max());
      }
    }
  };
  for (int trial = 0; trial < 3000; ++trial) {
    const int bits = 1 + static_cast<int>(rng() % 300);
    mpz_class z = 0;
    for (int b = 0; b < bits; b += 32) z = (z << 32) + static_cast<unsigned long>(rng() & 0xffffffffu);
    z >>= (32 - bits % 32) % 32;
    if (trial % 3 == 0) z = (mpz_class(1) << bits) - (trial % 2);  // powers of two and all-ones
    if (rng() % 2) z = -z;
    const long shift = static_cast<long>(rng() % 2300) - 1150 - bits;  // normal, subnormal, overflow
    check(z, shift);
  }
  check(mpz_class(1), 1023);   // 2^1023: the largest power of two
  check(mpz_class(3), 1023);   // overflows
  check(mpz_class(1), -1074);  // the least subnormal
  check(mpz_class(1), -1075);  // below it
  check(mpz_class(-5), -1076);
  EXPECT_EQ(enclose(mpz_class(0), 5), std::make_pair(0.0, 0.0));
  mpfr_clear(t);
}

namespace {

/// The grasp with every number rounded to the nearest double (exact doubles).
concur::grasp rounded(const concur::grasp& g) {
  double p[3][3], n[3][3], mu[3];
  for (int i = 0; i < 3; ++i) {
    for (int d = 0; d < 3; ++d) {
      p[i][d] = g[i].position[d].get_d();
      n[i][d] = g[i].inward_normal[d].get_d();
    }
    mu[i] = g.friction_coefficient(i).get_d();
  }
  return concur::make_grasp(p, n, mu[0], mu);
}

/// Double grasps of every sort: random in [-4, 4] scaled by 2^-40..2^40, and
/// the generator's exactly degenerate and near-degenerate grasps rounded to
/// doubles (many exact and near ties, so the integer data are needed).
std::vector<concur::grasp> double_grasps() {
  std::vector<concur::grasp> out;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-4, 4);
  std::uniform_int_distribution<int> e(-40, 40);
  while (out.size() < 400) {
    double p[3][3], n[3][3];
    const double s = std::ldexp(1.0, e(rng)), t = std::ldexp(1.0, e(rng));
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) {
        p[i][d] = s * x(rng);
        n[i][d] = t * x(rng);
      }
    try {
      out.push_back(concur::make_grasp(p, n, std::fabs(x(rng)) / 2));
    } catch (const std::invalid_argument&) {
    }
  }
  for (concur::generate_kind k : {concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const auto& g : concur::generate(k, 200, 3)) {
      try {
        out.push_back(rounded(g));
      } catch (const std::invalid_argument&) {
      }
    }
  // Planar, dyadic mu: rational directions and exact ties, as doubles.
  concur::test::random_grasps gen(17);
  for (int t = 0; t < 200; ++t) {
    const concur::grasp g = gen.planar_degenerate();
    if (g.friction_coefficient() == concur::rational(4, 3)) continue;
    out.push_back(rounded(g));
  }
  return out;
}

bool overlap(const CGAL::Interval_nt<false>& a, const interval& b) { return a.inf() <= b.sup() && b.inf() <= a.sup(); }

CGAL::Interval_nt<false> scaled(const CGAL::Interval_nt<false>& v, long e) {
  return {std::ldexp(v.inf(), static_cast<int>(e)), std::ldexp(v.sup(), static_cast<int>(e))};
}

/// The lazy setup's interval frame (from the double inputs) must enclose
/// the integer data computed later, scaled by the exponents it announces (a
/// wrong power of two or factor would make the tight intervals miss them).
void expect_lazy_setup_encloses_the_integer_data(const std::vector<concur::grasp>& grasps, int min_lazy,
                                                 int min_checked) {
  int lazy = 0, checked = 0;
  for (const auto& g : grasps) {
    const prepared p(g);
    if (!p.data().from_doubles()) continue;
    ++lazy;
    if (!p.all_sectors_exist()) continue;
    const auto& fi = p.interval_frame();
    const auto& fe = p.exact_frame();
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(overlap(scaled(enclose(fe.apex[i].x), -p.apex_exponent()), fi.apex[i].x));
      EXPECT_TRUE(overlap(scaled(enclose(fe.apex[i].y), -p.apex_exponent()), fi.apex[i].y));
      for (int sd = 0; sd < 2; ++sd) {
        EXPECT_TRUE(overlap(scaled(enclose(fe.dir[i][sd].x), -p.data().direction_exponent(i)), fi.dir[i][sd].x)) << i;
        EXPECT_TRUE(overlap(scaled(enclose(fe.dir[i][sd].y), -p.data().direction_exponent(i)), fi.dir[i][sd].y)) << i;
      }
      ++checked;
    }
  }
  EXPECT_GT(lazy, min_lazy);
  EXPECT_GT(checked, min_checked);
}

/// Exact ties are the same in any setup; near ties are signs the double
/// stages could not settle, and the two setups' intervals differ in width
/// (the lazy one is interval arithmetic on the inputs, the integer one
/// encloses each exact integer to an ulp), so a sign a few ulps from zero
/// may be near in one and settled in the other.
bool same_exact_tie(concur::tie_level a, concur::tie_level b) {
  return (a == concur::tie_level::exact) == (b == concur::tie_level::exact);
}

/// The lazy and the integer setup judge alike: sectors (and their angles),
/// criterion, polygons, force closure.
void expect_setups_judge_alike(const std::vector<concur::grasp>& grasps, int min_lazy, int min_ties,
                               int min_lazily_exact) {
  int lazy = 0, ties = 0, lazily = 0;
  for (const auto& g : grasps) {
    const prepared a(g), b(g, false);
    ASSERT_FALSE(b.data().from_doubles());
    lazy += a.data().from_doubles();
    const auto sa = sectors_of(a), sb = sectors_of(b);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(sa[i].exists, sb[i].exists);
      ASSERT_EQ(sa[i].tangent, sb[i].tangent);
      // Both within 2^-44 of the exact angle (docs/cli.md).
      EXPECT_NEAR(sa[i].delta_deg, sb[i].delta_deg, 0x1p-43 * sb[i].delta_deg);
      if (sa[i].exists) EXPECT_NEAR(*sa[i].half_angle_deg, *sb[i].half_angle_deg, 0x1p-43 * *sb[i].half_angle_deg);
    }
    const auto ca = criterion_of(a), cb = criterion_of(b);
    ASSERT_EQ(ca.verdict, cb.verdict);
    ASSERT_EQ(ca.permutations.size(), cb.permutations.size());
    for (std::size_t t = 0; t < ca.permutations.size(); ++t) {
      EXPECT_EQ(ca.permutations[t].inside, cb.permutations[t].inside);
      EXPECT_EQ(ca.permutations[t].boundary, cb.permutations[t].boundary);
      EXPECT_EQ(ca.permutations[t].outside, cb.permutations[t].outside);
      EXPECT_TRUE(same_exact_tie(ca.permutations[t].tie, cb.permutations[t].tie));
      ties += ca.permutations[t].boundary;
    }
    for (const bool boolean : {false, true}) {
      const auto pa = polygons_of(a, ca, regions_of(a), boolean), pb = polygons_of(b, cb, regions_of(b), boolean);
      for (const auto* q : {&pa.concurrent, &pa.equilibrium}) {
        const auto& r = q == &pa.concurrent ? pb.concurrent : pb.equilibrium;
        ASSERT_EQ(q->kind, r.kind);
        ASSERT_EQ(q->bounded, r.bounded);
        ASSERT_EQ(q->vertices.size(), r.vertices.size());
        ASSERT_EQ(q->area.has_value(), r.area.has_value());
        // Both faithful roundings of the exact area (docs/cli.md): at most
        // one double apart.
        if (q->area) EXPECT_TRUE(concur::test::within_ulps(*q->area, *r.area, 1)) << *q->area << " " << *r.area;
        // A bounded polygon's vertices start at its exact lowest vertex in
        // both setups (not where the approximations put it), so the lists
        // agree vertex by vertex: each coordinate faithfully rounded in both,
        // so at most one double apart (exact zeros 0 in both).
        if (q->kind == concur::polygon_kind::polygon && q->bounded)
          for (std::size_t k = 0; k < q->vertices.size(); ++k)
            for (int d = 0; d < 3; ++d)
              EXPECT_TRUE(concur::test::within_ulps(q->vertices[k][d], r.vertices[k][d], 1))
                  << "vertex " << k << ", coordinate " << d << ": " << q->vertices[k][d] << " " << r.vertices[k][d];
      }
      EXPECT_EQ(pa.cross_check.agree, pb.cross_check.agree);
      EXPECT_TRUE(same_exact_tie(pa.concurrent_tie, pb.concurrent_tie));
    }
    // The decision is the same; the witness is another interior point (the
    // sum of the extreme rays depends on how each contact's directions are
    // scaled), so only its existence is compared.
    const auto fa = force_closure_of(a), fb = force_closure_of(b);
    ASSERT_EQ(fa.force_closure, fb.force_closure);
    EXPECT_EQ(fa.witness.has_value(), fb.witness.has_value());
    EXPECT_TRUE(same_exact_tie(fa.decision_tie, fb.decision_tie));
    lazily += a.data().from_doubles() && a.signs().fallbacks() > 0;
  }
  EXPECT_GT(lazy, min_lazy);
  EXPECT_GT(ties, min_ties);
  EXPECT_GT(lazily, min_lazily_exact);  // exact fallbacks went through the lazily built integers
}

}  // namespace

TEST(exact_layer, lazy_setup_from_doubles_encloses_the_integer_data) {
  expect_lazy_setup_encloses_the_integer_data(double_grasps(), 350, 300);
}

TEST(exact_layer, lazy_and_integer_setups_judge_alike_on_doubles) {
  expect_setups_judge_alike(double_grasps(), 350, 10, 15);
}

namespace {

/// A point source over a fixed vertex, for evaluating point_against_line
/// outside the half-plane layer.
struct fixed_point {
  vertex v;
  template <class F>
  homogeneous_point<F> of(const frame<F>& f) const {
    return point_of(f, v);
  }
};

}  // namespace

// point_against_line is one polynomial in two arrangements (the factored
// form its cascade ends with, the expanded form callers evaluate first on
// shared data): they must be equal exactly, on every line against every
// crossing of two lines, including degenerate grasps with exact zeros.
TEST(exact_layer, both_arrangements_of_the_side_predicate_are_the_same_polynomial) {
  concur::test::random_grasps gen(23);
  int compared = 0, zeros = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const concur::grasp g = trial % 2 ? gen.next() : gen.planar_degenerate();
    const prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const frame<element>& fe = p.exact_frame();
    const auto& lines = sector_and_edge_lines();
    for (std::size_t a = 0; a < lines.size(); ++a)
      for (std::size_t b = a + 1; b < lines.size(); ++b) {
        const fixed_point pt{vertex{lines[a], lines[b], shared_apex(lines[a], lines[b]), {0, 0}}};
        for (const hp_line& h : lines) {
          using pred = point_against_line<fixed_point>;
          const vec2<element> dh = direction(fe, h);
          const element expanded = pred::expanded(dh, cross(dh, fe.apex[h.apex]), pt.of(fe));
          const element full = pred{h, &pt}(fe);
          ASSERT_EQ(sign(expanded - full), 0) << "trial " << trial;
          zeros += sign(full) == 0;
          ++compared;
        }
      }
  }
  EXPECT_GT(compared, 5000);
  EXPECT_GT(zeros, 500);  // points on lines: their own, and degenerate coincidences
}

// A pyramid's facets by gift wrapping (pyramid_facets) against every
// supporting plane through two edges, found by brute force (the O(m^3) test
// the witness check used before).

namespace {

using z3 = std::array<mpz_class, 3>;

z3 cross_z(const z3& a, const z3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
mpz_class dot_z(const z3& a, const z3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// h divided by the gcd of its coordinates (a canonical form of its direction).
z3 primitive(z3 h) {
  mpz_class g;
  mpz_gcd(g.get_mpz_t(), h[0].get_mpz_t(), h[1].get_mpz_t());
  mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), h[2].get_mpz_t());
  for (mpz_class& c : h) c /= g;
  return h;
}

std::set<std::array<std::string, 3>> as_set(const std::vector<z3>& hs) {
  std::set<std::array<std::string, 3>> out;
  for (const z3& h : hs) {
    const z3 p = primitive(h);
    out.insert({p[0].get_str(), p[1].get_str(), p[2].get_str()});
  }
  return out;
}

}  // namespace

TEST(pyramid, facets_by_gift_wrapping_are_the_supporting_planes_through_two_edges) {
  std::mt19937_64 rng(37);
  std::uniform_int_distribution<int> coord(-40, 40), count(3, 64), pick(0, 9);
  int pyramids = 0, with_extra = 0;
  for (int trial = 0; trial < 300; ++trial) {
    z3 n{coord(rng), coord(rng), coord(rng)};
    if (sgn(n[0]) == 0 && sgn(n[1]) == 0 && sgn(n[2]) == 0) continue;
    std::vector<z3> e;
    const int m = count(rng);
    while (static_cast<int>(e.size()) < m) {
      const z3 x{coord(rng), coord(rng), coord(rng)};
      if (sgn(dot_z(x, n)) > 0) e.push_back(x);
    }
    // Degenerate edges: a repeated direction (scaled), and sums of two
    // edges (on a facet when the two span one, inside otherwise).
    const std::size_t base = e.size();
    while (e.size() < 64 && pick(rng) < 4) {
      const std::size_t a = static_cast<std::size_t>(pick(rng)) % base, b = static_cast<std::size_t>(pick(rng) + 3) % base;
      if (pick(rng) < 5) e.push_back({2 * e[a][0], 2 * e[a][1], 2 * e[a][2]});
      else e.push_back({e[a][0] + e[b][0], e[a][1] + e[b][1], e[a][2] + e[b][2]});
      ++with_extra;
    }
    bool solid = false;  // some three edges span space
    for (std::size_t a = 0; a < e.size() && !solid; ++a)
      for (std::size_t b = a + 1; b < e.size() && !solid; ++b)
        for (std::size_t c = b + 1; c < e.size() && !solid; ++c) solid = sgn(dot_z(cross_z(e[a], e[b]), e[c])) != 0;
    if (!solid) continue;
    ++pyramids;
    std::vector<z3> brute;
    for (std::size_t a = 0; a < e.size(); ++a)
      for (std::size_t b = a + 1; b < e.size(); ++b) {
        z3 h = cross_z(e[a], e[b]);
        if (sgn(h[0]) == 0 && sgn(h[1]) == 0 && sgn(h[2]) == 0) continue;
        int side = 0;
        bool supporting = true;
        for (const z3& x : e) {
          const int s = sgn(dot_z(h, x));
          if (s != 0 && side != 0 && s != side) supporting = false;
          if (s != 0) side = s;
        }
        if (!supporting || side == 0) continue;
        if (side < 0)
          for (mpz_class& c : h) c = -c;
        brute.push_back(h);
      }
    std::vector<std::array<mpq_class, 3>> edges;
    for (const z3& x : e) edges.push_back({mpq_class(x[0]), mpq_class(x[1]), mpq_class(x[2])});
    const std::vector<z3> facets = pyramid_facets(edges, {mpq_class(n[0]), mpq_class(n[1]), mpq_class(n[2])});
    ASSERT_FALSE(facets.empty()) << trial;
    for (const z3& h : facets)
      for (const z3& x : e) EXPECT_GE(sgn(dot_z(h, x)), 0) << trial;  // inward
    EXPECT_EQ(as_set(facets), as_set(brute)) << trial;
    EXPECT_EQ(facets.size(), as_set(facets).size()) << trial;  // each facet once
  }
  EXPECT_GT(pyramids, 250);
  EXPECT_GT(with_extra, 100);
}
