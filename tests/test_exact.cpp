// The exact layer: signs of elements of Q(sqrt D1, sqrt D2, sqrt D3) against
// high-precision evaluation, exact zeros, dependent roots, non-finite filters.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <CGAL/gmpxx.h>

#include <cfenv>
#include <cmath>
#include <limits>
#include <random>

#include "exact/field.hpp"
#include "exact/prepared.hpp"
#include "support.hpp"

using namespace concur::detail;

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
  EXPECT_EQ(interval_sign(interval(1.0, HUGE_VAL)), 2);
  EXPECT_EQ(interval_sign(interval(-HUGE_VAL, -1.0)), 2);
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
    const prepared p(gen.next());
    if (!p.all_sectors_exist()) continue;
    const auto& fi = p.interval_frame();
    const auto& fe = p.exact_frame();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int x = 0; x < 2; ++x)
          for (int y = 0; y < 2; ++y) {
            int si, se;
            {
              CGAL::Protect_FPU_rounding<true> guard;
              si = interval_sign(cross(fi.dir[i][x], fi.dir[j][y]) * cross(fi.apex[j] - fi.apex[i], fi.dir[i][x]));
            }
            se = sign(cross(fe.dir[i][x], fe.dir[j][y]) * cross(fe.apex[j] - fe.apex[i], fe.dir[i][x]));
            if (si == 2) continue;
            ++decided;
            EXPECT_EQ(si, se);
          }
  }
  EXPECT_GT(decided, 1000);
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
