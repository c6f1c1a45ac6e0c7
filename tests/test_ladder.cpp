// The precision ladder between the double interval and exact arithmetic
// (docs/math.md 3b): the double-word filter's bound (double_word.hpp), the
// frames both stages read (ladder.hpp), and the cascade's signs with and
// without the ladder, against exact rationals and exact Q(sqrt D) signs, in
// every rounding mode of the caller.
#include <gtest/gtest.h>

#include <CGAL/gmpxx.h>

#include <algorithm>
#include <array>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <concur/generate.hpp>
#include <concur/io.hpp>

#include "exact/dw_frame.hpp"
#include "exact/ladder.hpp"
#include "internals.hpp"
#include "support.hpp"

using namespace concur::detail;
using concur::test::proved;

namespace {

using concur::test::rounding_modes;

/// An input of the double-word stage and the reals it stands for: the word
/// h + l itself and the two ends of its allowed error, h + l -+ e 2^-102 m
/// (clipped to |x| <= m).
struct input {
  double_word w;
  std::array<mpq_class, 3> reals;
};

mpq_class pow2(int e) {
  mpq_class r(1);
  if (e >= 0) mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  else mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  return r;
}

/// The dyadic value of an MPFR number, exactly.
mpq_class exact_value(mpfr_srcptr x) {
  if (mpfr_zero_p(x)) return 0;  // (its exponent is MPFR's least)
  mpz_class z;
  const long e = mpfr_get_z_2exp(z.get_mpz_t(), x);
  return mpq_class(z) * pow2(static_cast<int>(e));
}

/// Random words of every sort the frames produce: exponents from 2^-80 (below
/// the 2^-60 floor) to 2^2, a random low word, exact zeros and exact doubles
/// (e = 0).
input random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mant(0.5, 1), frac(-0.5, 0.5);
  std::uniform_int_distribution<int> expo(-80, 2), pick(0, 9);
  const int kind = pick(rng);
  input in;
  if (kind == 0) {
    in.reals = {0, 0, 0};
    return in;  // {0, 0, 0, 0}: exactly zero
  }
  double h = std::ldexp(mant(rng), expo(rng));
  if (pick(rng) < 5) h = -h;
  if (kind <= 2) {  // an exact double
    bool ok = true;
    in.w = double_word_exact(h, ok);
    in.reals = {mpq_class(h), mpq_class(h), mpq_class(h)};
    return in;
  }
  const double l = std::ldexp(frac(rng), std::ilogb(h) - 53);  // |l| <= ulp(h) / 2
  const double m = std::nextafter(std::fmax(std::fabs(h) * (1 + 0x1p-52), 0x1p-60), HUGE_VAL);
  // Error counts of every size an input takes: 64 (2^-96 m), or 1 to 8.
  const int e = kind <= 5 ? 64 : 1 + static_cast<int>(rng() % 8);
  in.w = {h, l, m, e, 1};
  const mpq_class c = mpq_class(h) + mpq_class(l), err = mpq_class(e) * pow2(-102) * mpq_class(m), mq(m);
  mpq_class lo = c - err, hi = c + err;
  if (lo < -mq) lo = -mq;
  if (hi > mq) hi = mq;
  in.reals = {c, lo, hi};
  return in;
}

/// The stage's sign, in rounding to nearest whatever the caller's mode.
template <class Shape>
std::optional<int> claimed(const Shape& shape, const std::vector<double_word>& w) {
  const nearest_rounding nearest;
  return proved(double_word_sign(shape(w)));
}

}  // namespace

TEST(double_word, claimed_signs_are_exact_for_every_real_within_the_bound) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> coin(0, 1);
  const auto ws = concur::test::predicate_shapes<double_word>();
  const auto qs = concur::test::predicate_shapes<mpq_class>();
  int decided = 0, zeros = 0, open = 0, beyond_doubles = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<input> in;
    for (int i = 0; i < 12; ++i) in.push_back(random_input(rng));
    // x0, x1 random exact doubles and x2 = x0 2^3 exactly: x3 = x1 2^-3
    // makes x0 x1 - x2 x3 an exact tie (returned: x1 2^-3).
    auto tie_base = [&] {
      bool ok = true;
      for (int k = 0; k < 2; ++k) {
        const double d = std::ldexp(0.5 + 0.5 * std::generate_canonical<double, 53>(rng), static_cast<int>(rng() % 40) - 20);
        in[static_cast<std::size_t>(k)].w = double_word_exact(d, ok);
        in[static_cast<std::size_t>(k)].reals = {mpq_class(d), mpq_class(d), mpq_class(d)};
      }
      const double a = std::ldexp(in[0].w.hi, 3);
      in[2].w = double_word_exact(a, ok);
      in[2].reals = {mpq_class(a), mpq_class(a), mpq_class(a)};
      return std::ldexp(in[1].w.hi, -3);
    };
    // Near ties: x0 x1 - x2 x3 about 2^-80 of its terms, far beyond a
    // double's resolution (x3 = x1 2^-3 moved by a low word of 2^-80
    // relatively, half the time).
    if (trial % 3 == 0) {
      bool ok = true;
      const double b = tie_base();
      const double tweak = coin(rng) ? std::ldexp(b, -80) : 0;
      in[3].w = double_word_exact(b, ok);
      in[3].w.lo = tweak;
      in[3].reals = {mpq_class(b) + mpq_class(tweak), mpq_class(b) + mpq_class(tweak), mpq_class(b) + mpq_class(tweak)};
    }
    // Ties at the bound itself: x0 x1 - x2 x3 with x2 = 8 x0 and x3 = x1 / 8
    // moved by 2^-96 to 2^-103 of itself, x3 known only within
    // e3 2^-102 m3 (e3 = 1 to 8), its reals at the ends of that error: a
    // threshold four times below the count's claims wrong signs here (m, the
    // sum of both terms' magnitudes, is twice the error's scale).
    if (trial % 3 == 1) {
      const double b = tie_base();
      const int e3 = 1 + static_cast<int>(rng() % 8);
      const double tweak = std::ldexp(b, -96 - static_cast<int>(rng() % 8)) * (coin(rng) ? 1 : -1);
      const double m3 = std::nextafter(std::fabs(b) * (1 + 0x1p-52), HUGE_VAL);
      in[3].w = {b, tweak, m3, e3, 1};
      const mpq_class c = mpq_class(b) + mpq_class(tweak), err = mpq_class(e3) * pow2(-102) * mpq_class(m3);
      in[3].reals = {c, c - err, c + err};
    }
    std::vector<double_word> w;
    for (const input& x : in) w.push_back(x.w);
    std::vector<std::vector<mpq_class>> reals(3);
    for (const input& x : in)
      for (int r = 0; r < 3; ++r) reals[static_cast<std::size_t>(r)].push_back(x.reals[static_cast<std::size_t>(coin(rng) ? r : 0)]);
    for (std::size_t k = 0; k < ws.size(); ++k) {
      const int mode = rounding_modes[trial % 4];
      std::fesetround(mode);
      const std::optional<int> proof = claimed(ws[k], w);
      std::fesetround(FE_TONEAREST);
      if (!proof) {
        ++open;
        continue;
      }
      ++decided;
      zeros += *proof == 0;
      const mpq_class exact = qs[k](reals[0]);
      // Beyond doubles: the value is below 2^-60 of the terms' size.
      if (*proof != 0 && trial % 3 == 0 && k == 0 && abs(exact) < pow2(-60) * abs(reals[0][0] * reals[0][1])) ++beyond_doubles;
      for (const auto& x : reals) ASSERT_EQ(sgn(qs[k](x)), *proof) << "trial " << trial << " shape " << k << " mode " << mode;
    }
  }
  EXPECT_GT(decided, 40000);
  EXPECT_GT(open, 5000);
  EXPECT_GT(zeros, 2500);
  EXPECT_GT(beyond_doubles, 1000);  // ties no double stage could settle
  std::printf("claimed %d (%d zeros, %d beyond doubles), left open %d\n", decided, zeros, beyond_doubles, open);
}

TEST(double_word, operations_keep_their_error_bound) {
  // |v - x| <= t(e) F with t(e) = (1 + 2^-102)^e - 1 <= e 2^-102 (1 + 2^-90)
  // for e <= 1000, checked exactly on random sums and products of exact
  // doubles (x = v at the leaves).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mant(0.5, 1);
  std::uniform_int_distribution<int> expo(-50, 50), op(0, 2), pick(0, 7);
  for (int trial = 0; trial < 5000; ++trial) {
    struct node {
      double_word w;
      mpq_class x, f;
    };
    std::vector<node> pool;
    for (int i = 0; i < 8; ++i) {
      bool ok = true;
      const double d = std::ldexp(mant(rng), expo(rng)) * (pick(rng) < 4 ? -1 : 1);
      const double_word w = double_word_exact(d, ok);
      pool.push_back({w, mpq_class(d), mpq_class(w.m)});
    }
    const nearest_rounding nearest;
    for (int step = 0; step < 12; ++step) {
      const node &a = pool[static_cast<std::size_t>(pick(rng)) % pool.size()], &b = pool[static_cast<std::size_t>(pick(rng)) % pool.size()];
      node c;
      const mpq_class va = mpq_class(a.w.hi) + mpq_class(a.w.lo), vb = mpq_class(b.w.hi) + mpq_class(b.w.lo);
      mpq_class exact_op;  // the operation on the words' exact values
      switch (op(rng)) {
        case 0: c = {a.w + b.w, a.x + b.x, a.f + b.f}, exact_op = va + vb; break;
        case 1: c = {a.w - b.w, a.x - b.x, a.f + b.f}, exact_op = va - vb; break;
        default: c = {a.w * b.w, a.x * b.x, a.f * b.f}, exact_op = va * vb; break;
      }
      if (c.w.e > 1000 || !(c.w.m < 0x1p900)) continue;
      const mpq_class v = mpq_class(c.w.hi) + mpq_class(c.w.lo);
      // One operation on exact words: JMP's bounds (below 5u^2, u = 2^-53),
      // with 2^-103 as the proof uses it, plus 2^-1066 for underflow.
      ASSERT_LE(abs(v - exact_op), pow2(-103) * abs(exact_op) + pow2(-1066)) << "trial " << trial << " step " << step;
      const mpq_class t = mpq_class(c.w.e) * pow2(-102) * (1 + pow2(-90));
      ASSERT_LE(abs(v - c.x), t * c.f) << "trial " << trial << " step " << step;
      ASSERT_GE(mpq_class(c.w.m), c.f * (1 - mpq_class(c.w.e) * pow2(-52)));  // m >= F (1 - 2^-53)^e
      if (c.w.hi == 0) ASSERT_EQ(c.w.lo, 0);  // a normalised word
      else ASSERT_LE(std::fabs(c.w.lo), std::ldexp(1.0, std::ilogb(c.w.hi) - 53));
      pool.push_back(c);
    }
  }
}

TEST(mp_interval, products_are_the_hull_of_the_end_products) {
  // Every sign case of the factors (each end of one sign, or holding 0), on
  // small integers whose products are exact at 64 bits: the product is
  // exactly [min, max] of the four end products.
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> v(-9, 9);
  int cases[3][3] = {};
  for (int trial = 0; trial < 4000; ++trial) {
    int al = v(rng), ah = v(rng), bl = v(rng), bh = v(rng);
    if (al > ah) std::swap(al, ah);
    if (bl > bh) std::swap(bl, bh);
    const mp_interval a = mp_interval::between(al, ah, 64), b = mp_interval::between(bl, bh, 64);
    const mp_interval p = a * b;
    const int ends[] = {al * bl, al * bh, ah * bl, ah * bh};
    ASSERT_EQ(exact_value(p.lo()), *std::min_element(ends, ends + 4)) << al << " " << ah << " " << bl << " " << bh;
    ASSERT_EQ(exact_value(p.hi()), *std::max_element(ends, ends + 4)) << al << " " << ah << " " << bl << " " << bh;
    auto sign_case = [](int lo, int hi) { return lo >= 0 ? 0 : hi <= 0 ? 1 : 2; };
    ++cases[sign_case(al, ah)][sign_case(bl, bh)];
  }
  for (const auto& row : cases)
    for (int c : row) EXPECT_GT(c, 50);  // every pair of sign cases met
}

TEST(double_word, degree_and_error_count_bound_what_is_claimed) {
  bool ok = true;
  input one;
  one.w = {1, 0, 1, 64, 1};  // an input known within 2^-96
  double_word p = one.w;
  for (int n = 2; n <= 15; ++n) p = p * one.w;
  EXPECT_EQ(p.e, 15 * 64 + 14);
  EXPECT_EQ(p.d, 15);
  EXPECT_EQ(proved(double_word_sign(p)), 1);
  EXPECT_EQ(proved(double_word_sign(p * one.w)), std::nullopt);  // e beyond 1000
  // Exact inputs count no error, but degree 16 is past the bound's
  // reach (a product of magnitudes 2^-60 may underflow) all the same.
  const double_word x = double_word_exact(1, ok);
  EXPECT_EQ(x.e, 0);
  double_word q = x;
  for (int n = 2; n <= 15; ++n) q = q * x;
  EXPECT_EQ(q.d, 15);
  EXPECT_EQ(proved(double_word_sign(q)), 1);
  EXPECT_EQ(proved(double_word_sign(q * x)), std::nullopt);
  const double_word c = double_word_exact(3, ok);
  EXPECT_EQ(proved(double_word_sign(c * c - c * c)), std::nullopt);  // 9 - 9 exactly, but m = 18 claims no zero
  EXPECT_EQ(proved(double_word_sign(double_word{} * c)), 0);         // m = 0: exactly zero
  const double_word huge{0x1p899, 0, 0x1p899, 64, 1};
  EXPECT_EQ(proved(double_word_sign(huge * huge)), std::nullopt);  // m beyond 2^900: nothing is claimed
  EXPECT_FALSE((double_word_exact(HUGE_VAL, ok), ok));
  // The threshold follows the count: a value 2^-95 of its magnitude is
  // claimed with inputs known within 2^-101, not with inputs within 2^-96.
  const double_word a{1, 0, 1, 2, 1}, b{1, 0x1p-95, 1 + 0x1p-52, 2, 1};
  EXPECT_EQ(proved(double_word_sign(b - a)), 1);  // e = 3: 3 2^-102 (2 + 2^-52) < 2^-95
  const double_word a64{1, 0, 1, 64, 1}, b64{1, 0x1p-95, 1 + 0x1p-52, 64, 1};
  EXPECT_EQ(proved(double_word_sign(b64 - a64)), std::nullopt);  // e = 65: 65 2^-102 2 > 2^-95
}

TEST(double_word, inputs_meet_their_error_count) {
  // double_word_input(h, l, err): |x - (h + l)| <= err must give
  // e 2^-102 m >= err, |h + l| <= m and m >= 2^-60, for errors of every size.
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> mant(0.5, 1), frac(-0.5, 0.5);
  std::uniform_int_distribution<int> expo(-90, 60), rel(80, 130);
  int small = 0, large = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double h = std::ldexp(mant(rng), expo(rng)) * (rng() % 2 ? -1 : 1);
    const double l = std::ldexp(frac(rng), std::ilogb(h) - 52);
    const double err = trial % 7 == 0 ? 0 : std::ldexp(mant(rng), std::ilogb(h) - rel(rng));
    bool ok = true;
    const double_word w = double_word_input(h, l, err, ok);
    ASSERT_TRUE(ok);
    const mpq_class m(w.m), bound = mpq_class(w.e) * pow2(-102) * m;
    EXPECT_GE(bound, mpq_class(err)) << trial;
    EXPECT_LE(abs(mpq_class(h) + mpq_class(l)) + mpq_class(err), m) << trial;  // every real within err: |x| <= m
    EXPECT_GE(w.m, 0x1p-60);
    EXPECT_EQ(w.d, 1);
    EXPECT_LE(w.e, 65);
    if (err == 0) EXPECT_EQ(w.e, 0);
    (w.e < 64 ? small : large) += 1;
  }
  EXPECT_GT(small, 5000);
  EXPECT_GT(large, 2000);
  // A tiny error beside a huge value (an integer ball's 2^-1060): the
  // quotient underflows, and the count must still be at least 1.
  bool ok = true;
  const double_word w = double_word_input(0x1p700, 0, 0x1p-1060, ok);
  ASSERT_TRUE(ok);
  EXPECT_GE(w.e, 1);
  EXPECT_GE(mpq_class(w.e) * pow2(-102) * mpq_class(w.m), pow2(-1060));
}

namespace {

/// sign(a + b sqrt(d)) for integers (d >= 0).
int sign_with_root(const mpz_class& a, const mpz_class& b, const mpz_class& d) {
  const int sa = sgn(a), sb = d == 0 ? 0 : sgn(b);
  if (sb == 0) return sa;
  if (sa == 0 || sa == sb) return sa != 0 ? sa : sb;
  return sa * sgn(mpz_class(a * a - b * b * d));
}

/// sign(x - q) for x = (s + b sqrt(d)) 2^-g and a rational q, exactly.
int compare(const mpz_class& s, const mpz_class& b, const mpz_class& d, long g, const mpq_class& q) {
  // (s + b sqrt d) den - num 2^g with q = num / den.
  const mpq_class q2 = q * pow2(static_cast<int>(g));
  const mpz_class a = s * q2.get_den() - q2.get_num();
  return sign_with_root(a, mpz_class(b * q2.get_den()), d);
}

/// Grasps of every sort for the ladder: the generator's near, degenerate,
/// tangent and fc-tie ones, random doubles at many scales.
std::vector<concur::grasp> ladder_grasps() {
  std::vector<concur::grasp> out;
  for (concur::generate_kind k : {concur::generate_kind::near, concur::generate_kind::degenerate,
                                  concur::generate_kind::tangent, concur::generate_kind::fc_tie})
    for (const auto& g : concur::generate(k, k == concur::generate_kind::near ? 150 : 60, 13)) out.push_back(g);
  std::mt19937_64 rng(29);
  // Numbers of widely mixed magnitudes (exponents -400 to 400 within one
  // grasp, beyond binary64): the double stages decide nothing, the frames'
  // scales differ by thousands of bits between contacts.
  std::uniform_int_distribution<int> mant(100000, 999999), pick(0, 4);
  const int exps[] = {-400, -300, 0, 300, 400};
  for (int t = 0; t < 40; ++t) {
    std::string line = "{\"mu\":\"" + std::to_string(mant(rng)) + "e" + std::to_string(exps[pick(rng)]) + "\",\"contacts\":[";
    for (int i = 0; i < 3; ++i) {
      line += i ? ",{" : "{";
      for (const char* key : {"position", "normal"}) {
        line += std::string(key == std::string("normal") ? "," : "") + "\"" + key + "\":[";
        for (int d = 0; d < 3; ++d)
          line += (d ? ",\"" : "\"") + std::to_string(mant(rng)) + "e" + std::to_string(exps[pick(rng)]) + "\"";
        line += "]";
      }
      line += "}";
    }
    line += "]}";
    try {
      out.push_back(concur::parse_grasp(line));
    } catch (const std::exception&) {
    }
  }
  concur::test::add_random_double_grasps(out, 430, rng, 200);
  return out;
}

}  // namespace

TEST(ladder, frames_enclose_the_exact_frame) {
  // Every entry of the MPFR frame and of the frame of double-word balls
  // (dw_frame.hpp) encloses the exact frame's entry scaled as the interval
  // frame, and every double-word entry made from either meets its input
  // bound (|x - (h + l)| <= 2^-96 m, |x| <= m), checked in exact Q(sqrt D).
  int entries = 0, from_balls = 0, integer_setup = 0, tight = 0, near_zero = 0, small_counts = 0;
  for (const auto& g : ladder_grasps()) {
    const prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const planar_data& data = p.data();
    const frame<mp_interval>& mf = p.mp_frame();
    frame<double_word> dw, dwb;
    ASSERT_TRUE(make_double_word_frame(mf, dw));
    const dw_setup* balls = p.dw();
    const bool have_balls = balls && make_double_word_frame(balls->f, dwb);
    auto input_bound = [&](const mpz_class& s, const mpz_class& b, const mpz_class& d, long shift,
                           const double_word& w) {
      // The input's own count: |x - (h + l)| <= e 2^-102 m (double_word.hpp).
      const mpq_class c = mpq_class(w.hi) + mpq_class(w.lo), err = mpq_class(w.e) * pow2(-102) * mpq_class(w.m);
      EXPECT_GE(compare(s, b, d, shift, c - err), 0);
      EXPECT_LE(compare(s, b, d, shift, c + err), 0);
      EXPECT_GE(compare(s, b, d, shift, -mpq_class(w.m)), 0);
      EXPECT_LE(compare(s, b, d, shift, mpq_class(w.m)), 0);
      EXPECT_LE(abs(c), mpq_class(w.m));
      EXPECT_TRUE(w.m == 0 || w.m >= 0x1p-60);
      EXPECT_TRUE(w.e >= 0 && w.e <= 65 && w.d == (w.m == 0 ? 0 : 1)) << w.e << " " << w.d;
      small_counts += w.m != 0 && w.e < 16;
    };
    auto check = [&](const mpz_class& s, const mpz_class& b, const mpz_class& d, long shift, const mp_interval& v,
                     const double_word& w, const dw_ball* ball, const double_word* wb) {
      EXPECT_GE(compare(s, b, d, shift, exact_value(v.lo())), 0);      // lo <= x
      EXPECT_LE(compare(s, b, d, shift, exact_value(v.hi())), 0);      // x <= hi
      input_bound(s, b, d, shift, w);
      ++entries;
      if (!ball) return;
      const mpq_class c = mpq_class(ball->hi) + mpq_class(ball->lo), r(ball->r);
      EXPECT_GE(compare(s, b, d, shift, c - r), 0);  // the ball holds x
      EXPECT_LE(compare(s, b, d, shift, c + r), 0);
      input_bound(s, b, d, shift, *wb);
      ++from_balls;
      // In the integer setup the conjugate form keeps a direction's ball
      // within 2^-97 however close to 0 it is.
      if (data.from_doubles()) return;  // (the doubles' formulas: within 2^-96)
      ++integer_setup;
      if (ball->exact_zero() || ball->r * 0x1p97 <= std::fabs(ball->hi)) ++tight;
      const mpq_class terms = abs(mpq_class(s)) * pow2(static_cast<int>(-shift));
      if (!ball->exact_zero() && abs(c) < terms * pow2(-30)) ++near_zero;
    };
    for (int i = 0; i < 3; ++i) {
      const auto& a = data.apex(i);
      auto ball = [&](const dw_ball& x) { return have_balls ? &x : nullptr; };
      check(a[0], 0, 0, data.apex_exponent(), mf.apex[i].x, dw.apex[i].x, ball(balls->f.apex[i].x), &dwb.apex[i].x);
      check(a[1], 0, 0, data.apex_exponent(), mf.apex[i].y, dw.apex[i].y, ball(balls->f.apex[i].y), &dwb.apex[i].y);
      const sector_exact& se = data.exact_sector(i);
      for (int sd = 0; sd < 2; ++sd) {
        const mpz_class bx = sd == plus ? se.w[0] : mpz_class(-se.w[0]), by = sd == plus ? se.w[1] : mpz_class(-se.w[1]);
        check(se.s[0], bx, se.d, data.direction_exponent(i), mf.dir[i][sd].x, dw.dir[i][sd].x,
              ball(balls->f.dir[i][sd].x), &dwb.dir[i][sd].x);
        check(se.s[1], by, se.d, data.direction_exponent(i), mf.dir[i][sd].y, dw.dir[i][sd].y,
              ball(balls->f.dir[i][sd].y), &dwb.dir[i][sd].y);
      }
    }
  }
  EXPECT_GT(entries, 2500);
  EXPECT_GT(from_balls, entries * 9 / 10);
  // Near grasps have direction coordinates 1e-14 of their terms: their
  // balls stay within 2^-97 all the same.
  EXPECT_GT(near_zero, 100);
  EXPECT_GT(integer_setup, from_balls / 2);
  EXPECT_EQ(tight, integer_setup);
  EXPECT_GT(small_counts, entries);  // most inputs (of both frames) known far better than 2^-96
}

namespace {
/// A vertex's point in any frame (point_against_line's Point).
struct vertex_at {
  const vertex* v;
  template <class F>
  homogeneous_point<F> of(const frame<F>& f) const {
    return point_of(f, *v);
  }
};
}  // namespace

TEST(ladder, signs_are_the_exact_ones_in_every_rounding_mode) {
  // Every criterion and half-plane sign of every grasp, through the cascade
  // with the ladder (each caller rounding mode) and without it (exact after
  // the double interval): the same signs, the same exact zeros.  The ladder's
  // stages must settle some of them (near ties), or this shows nothing.
  sign_stage_counts settled;
  int compared = 0;
  int g_index = 0;
  for (const auto& g : ladder_grasps()) {
    const int mode = rounding_modes[g_index++ % 4];
    const prepared with(g), without(g, true, true, false);
    if (!with.all_sectors_exist()) continue;
    std::vector<std::function<certified_sign(const prepared&)>> signs;
    for (int i = 0; i < 3; ++i)
      for (int x = 0; x < 2; ++x)
        for (int j = 0; j < 3; ++j)
          for (int y = 0; y < 2; ++y) {
            signs.push_back([=](const prepared& p) { return p.signs().sign(rays_orientation{i, side(x), j, side(y)}); });
            for (int k = 0; k < 3; ++k)
              for (int s = 0; s < 2; ++s)
                if (i != j)
                  signs.push_back([=](const prepared& p) {
                    return p.signs().sign(crossing_against_boundary{i, side(x), j, side(y), k, side(s)});
                  });
          }
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q)
        for (int s = 0; s < 2; ++s)
          if (p != q) {
            signs.push_back([=](const prepared& pr) { return pr.signs().sign(apex_against_boundary{p, q, side(s)}); });
            signs.push_back([=](const prepared& pr) {
              return pr.signs().sign(apex_and_ray{apex_and_ray::off_line, p, q, side(s)});
            });
          }
    // The vertices of T and of T with the triangle (computed exactly, without
    // the ladder) against every boundary line, and their turns: the signs of
    // the polygons, whose near ties reach the MPFR stage.
    const exact_regions regions = regions_of(without);
    std::vector<const region*> both = {&regions.concurrent, &regions.equilibrium};
    for (const region* r : both)
      for (std::size_t a = 0; a < r->vertices.size(); ++a) {
        const vertex* va = &r->vertices[a];
        for (const hp_line& h : sector_and_edge_lines())
          signs.push_back([=](const prepared& p) {
            const vertex_at point{va};
            return p.signs().sign(point_against_line<vertex_at>{h, &point});
          });
        for (std::size_t b = a + 1; b < r->vertices.size(); ++b)
          for (std::size_t c = b + 1; c < r->vertices.size(); ++c) {
            const vertex *vb = &r->vertices[b], *vc = &r->vertices[c];
            signs.push_back([=](const prepared& p) { return p.signs().sign(vertices_orientation{va, vb, vc}); });
          }
      }
    for (const auto& sign : signs) {
      std::fesetround(mode);
      const certified_sign a = sign(with);
      std::fesetround(FE_TONEAREST);
      const certified_sign b = sign(without);
      ASSERT_EQ(a.value, b.value) << "grasp " << g_index << " mode " << mode;
      ASSERT_EQ(a.tie, b.tie) << "grasp " << g_index;  // the tie levels do not depend on the ladder
      ++compared;
    }
    const sign_stage_counts& c = with.signs().stage_counts();
    settled.double_word += c.double_word;
    settled.mp_interval += c.mp_interval;
    settled.exact += c.exact;
  }
  EXPECT_GT(compared, 30000);
  EXPECT_GT(settled.double_word, 200);
  EXPECT_GT(settled.mp_interval, 200);
  std::printf("compared %d signs; double word %d, MPFR %d, exact %d\n", compared, settled.double_word,
              settled.mp_interval, settled.exact);
}

TEST(ladder, judgments_are_the_same_without_it) {
  // Everything a judgment computes, with and without the ladder, on the
  // grasps whose signs reach it.
  int judged = 0, reached = 0, witnessed = 0;
  for (const auto& g : ladder_grasps()) {
    const prepared with(g), without(g, true, true, false);
    const auto ca = criterion_of(with), cb = criterion_of(without);
    ASSERT_EQ(ca.verdict, cb.verdict);
    ASSERT_EQ(ca.failed_step, cb.failed_step);
    ASSERT_EQ(ca.permutations.size(), cb.permutations.size());
    for (std::size_t t = 0; t < ca.permutations.size(); ++t) EXPECT_EQ(ca.permutations[t].tie, cb.permutations[t].tie);
    if (!with.all_sectors_exist()) continue;
    const auto pa = polygons_of(with, ca, regions_of(with), false), pb = polygons_of(without, cb, regions_of(without), false);
    for (const bool eq : {false, true}) {
      const auto& a = eq ? pa.equilibrium : pa.concurrent;
      const auto& b = eq ? pb.equilibrium : pb.concurrent;
      ASSERT_EQ(a.kind, b.kind);
      ASSERT_EQ(a.bounded, b.bounded);
      ASSERT_EQ(a.vertices.size(), b.vertices.size());
    }
    const auto fa = force_closure_of(with), fb = force_closure_of(without);
    ASSERT_EQ(fa.force_closure, fb.force_closure);
    ASSERT_EQ(fa.witness.has_value(), fb.witness.has_value());
    if (fa.witness) {  // one witness in every frame: the same lines of action
      EXPECT_EQ(fa.witness->meet, fb.witness->meet);
      EXPECT_EQ(fa.witness->point_in_triangle, fb.witness->point_in_triangle);
      witnessed += 1;
    }
    reached += with.signs().stage_counts().double_word + with.signs().stage_counts().mp_interval > 0;
    ++judged;
  }
  EXPECT_GT(judged, 150);
  EXPECT_GT(reached, 30);
  EXPECT_GT(witnessed, 20);
}

TEST(ladder, every_stage_reads_one_witness) {
  // The lines of action of the witness (parallel or meeting, the point in
  // the triangle or not) decided by the whole cascade and by exact
  // arithmetic alone: the same, so every stage evaluates the same witness
  // (the exact frames scale its terms as the scaled frames do, forces.cpp).
  // The generator's near, degenerate and tangent grasps, read as binary64
  // and as rationals: those whose filter witness fails (forces null) take
  // the witness straight from the cascade.
  int witnessed = 0;
  for (concur::generate_kind k : {concur::generate_kind::degenerate, concur::generate_kind::tangent,
                                  concur::generate_kind::near})
    for (const auto& exact : concur::generate(k, 300, 1))
      for (const bool as_double : {false, true}) {
        concur::grasp g = exact;
        if (as_double) {
          double p[3][3], n[3][3];
          for (int i = 0; i < 3; ++i)
            for (int d = 0; d < 3; ++d) {
              p[i][d] = exact[i].position[static_cast<std::size_t>(d)].get_d();
              n[i][d] = exact[i].inward_normal[static_cast<std::size_t>(d)].get_d();
            }
          try {
            g = concur::make_grasp(p, n, exact.friction_coefficient(0).get_d());
          } catch (const std::invalid_argument&) {
            continue;
          }
        }
        const prepared cascade(g), alone(g, true, false, false, false);
        const auto fa = force_closure_of(cascade), fb = force_closure_of(alone);
        ASSERT_EQ(fa.force_closure, fb.force_closure);
        if (!fa.witness) continue;
        EXPECT_EQ(fa.witness->meet, fb.witness->meet);
        EXPECT_EQ(fa.witness->point_in_triangle, fb.witness->point_in_triangle);
        witnessed += !fa.witness->forces_inside;
      }
  EXPECT_GT(witnessed, 5);  // forces null: the exact witness's lines
}

TEST(ladder, one_witness_for_numbers_of_mixed_magnitudes) {
  // A line of compare_outputs.py's mutated corpus (exponents -400 to 400,
  // mu = 1e400): the double stages decide nothing, the contacts' frame scales
  // differ by thousands of bits, and the MPFR stage decides four signs.  When
  // the scaled frames' witness was not the exact frame's (each term scaled
  // differently), the cascade put the lines' meeting point inside the
  // triangle and exact arithmetic alone outside.
  const concur::grasp g = concur::parse_grasp("{\"id\":\"h0\",\"mu\":\"1e400\",\"contacts\":[{\"position\":[\"244017412365089e0\",\"314668236969581e300\",\"862132511034526e300\"],\"normal\":[\"179698809317874e0\",\"897509703388023e-400\",\"156238334271049e400\"]},{\"position\":[\"695190355470621e-300\",\"142650659356799e-400\",\"1997727762809e-300\"],\"normal\":[\"981116440484026e-400\",\"235823792141235e300\",\"242613140208812e400\"]},{\"position\":[\"982242553074010e-300\",\"325726739806733e400\",\"607111661381929e0\"],\"normal\":[\"763172206761103e-400\",\"230560826907298e0\",\"777595103958581e-300\"]}]}");
  const prepared cascade(g), alone(g, true, false, false, false);
  const auto fa = force_closure_of(cascade), fb = force_closure_of(alone);
  ASSERT_TRUE(fa.force_closure);
  ASSERT_TRUE(fb.force_closure);
  ASSERT_TRUE(fa.witness && fb.witness);
  EXPECT_GT(cascade.signs().stage_counts().mp_interval, 0);
  EXPECT_EQ(fa.witness->meet, fb.witness->meet);
  EXPECT_EQ(fa.witness->point_in_triangle, fb.witness->point_in_triangle);
}

// ---------------------------------------------------------------------------
// Double-word balls (dw_ball.hpp): the printed approximations' second stage.

namespace {

/// A ball and three reals it stands for: its centre and the two ends.
struct ball_case {
  dw_ball b;
  std::array<mpq_class, 3> reals;
};

mpq_class centre(const dw_ball& b) { return mpq_class(b.hi) + mpq_class(b.lo); }

/// Random balls of the sorts the frames produce: exact doubles (radius 0),
/// exact zeros, full double words with radii from 2^-110 to 2^-40 of the
/// value, exponents 2^-70 to 2^70.
ball_case random_ball(std::mt19937_64& rng, bool positive = false) {
  std::uniform_real_distribution<double> mant(0.5, 1), frac(-0.5, 0.5);
  std::uniform_int_distribution<int> expo(-70, 70), pick(0, 9), rad(40, 110);
  ball_case c;
  const int kind = pick(rng);
  if (kind == 0 && !positive) {
    c.reals = {0, 0, 0};
    return c;
  }
  double h = std::ldexp(mant(rng), expo(rng));
  if (!positive && pick(rng) < 5) h = -h;
  c.b.hi = h;
  if (kind >= 3) c.b.lo = std::ldexp(frac(rng), std::ilogb(h) - 52);  // |lo| <= ulp(h) / 2
  if (kind >= 5) c.b.r = std::ldexp(std::fabs(h), -rad(rng));
  const mpq_class v = centre(c.b), r(c.b.r);
  c.reals = {v, v - r, v + r};
  return c;
}

/// |x - v| <= r, exactly.
bool encloses(const dw_ball& z, const mpq_class& x) {
  if (!z.finite()) return true;  // decides nothing
  return abs(x - centre(z)) <= mpq_class(z.r);
}

/// The operation in rounding to nearest, whatever the caller's mode.
template <class Op>
dw_ball nearest(int mode, Op&& op) {
  std::fesetround(mode);
  dw_ball z;
  {
    const nearest_rounding n;
    z = op();
  }
  std::fesetround(FE_TONEAREST);
  return z;
}

}  // namespace

TEST(dw_ball, every_operation_encloses_the_exact_result) {
  std::mt19937_64 rng(23);
  int checked = 0, roots = 0, quotients = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int mode = concur::test::rounding_modes[trial % 4];
    ball_case a = random_ball(rng), b = random_ball(rng);
    if (trial % 5 == 0) {  // near cancellation: b = -(a moved by its radius or a low word)
      b = a;
      b.b = -a.b;
      b.b.lo = a.b.lo == 0 ? std::ldexp(a.b.hi, -70) : -a.b.lo * 0.5;
      const mpq_class v = centre(b.b), r(b.b.r);
      b.reals = {v, v - r, v + r};
    }
    const dw_ball sum = nearest(mode, [&] { return a.b + b.b; });
    const dw_ball difference = nearest(mode, [&] { return a.b - b.b; });
    const dw_ball product = nearest(mode, [&] { return a.b * b.b; });
    const dw_ball quotient = nearest(mode, [&] { return a.b / b.b; });
    for (const mpq_class& x : a.reals)
      for (const mpq_class& y : b.reals) {
        EXPECT_TRUE(encloses(sum, x + y)) << trial;
        EXPECT_TRUE(encloses(difference, x - y)) << trial;
        EXPECT_TRUE(encloses(product, x * y)) << trial;
        if (quotient.finite()) {
          ASSERT_NE(y, 0);
          EXPECT_TRUE(encloses(quotient, x / y)) << trial;
        }
        ++checked;
      }
    quotients += quotient.finite();
    // A chain: (a b + c) / b - a, whose exact value is c / b.
    const ball_case c = random_ball(rng);
    const dw_ball chain = nearest(mode, [&] { return (a.b * b.b + c.b) / b.b - a.b; });
    if (chain.finite()) EXPECT_TRUE(encloses(chain, (a.reals[1] * b.reals[2] + c.reals[1]) / b.reals[2] - a.reals[1]));
    // sqrt: (v - r)^2 <= x <= (v + r)^2 for every real x of the ball.
    const ball_case p = random_ball(rng, true);
    const dw_ball root = nearest(mode, [&] { return sqrt(p.b); });
    if (!root.finite()) continue;
    ++roots;
    const mpq_class lo = centre(root) - mpq_class(root.r), hi = centre(root) + mpq_class(root.r);
    for (const mpq_class& x : p.reals) {
      EXPECT_GE(hi, 0);
      EXPECT_LE(x, hi * hi) << trial;
      if (lo > 0) EXPECT_GE(x, lo * lo) << trial;
    }
    // And its radius is about 2^-100 of the value plus the input's share.
    EXPECT_LE(root.r, 0x1p-100 * root.hi + 2 * p.b.r / std::sqrt(p.b.hi) + 0x1p-1000);
  }
  EXPECT_EQ(checked, 20000 * 9);
  EXPECT_GT(roots, 15000);
  EXPECT_GT(quotients, 15000);
}

TEST(dw_ball, exact_zeros_stay_exact) {
  const nearest_rounding n;
  const dw_ball zero{}, x{3, 0x1p-60, 0x1p-90};
  EXPECT_TRUE((zero * x).exact_zero());
  EXPECT_TRUE((x * zero).exact_zero());
  EXPECT_TRUE((zero / x).exact_zero());
  const dw_ball s = x + zero;
  EXPECT_EQ(s.hi, x.hi);
  EXPECT_EQ(s.r, x.r);
  bool known = false;
  EXPECT_EQ(dw_sign(zero, known), 0);
  EXPECT_TRUE(known);
  EXPECT_EQ(faithful_double(zero), 0.0);
  // Not exactly zero: x - x holds 0 and proves nothing.
  dw_sign(x - x, known);
  EXPECT_FALSE(known);
  EXPECT_FALSE(faithful_double(x - x));
}

TEST(dw_ball, integers_read_from_their_limbs_give_the_gmp_ball) {
  // Integers of every length up to 1,100 bits, random and structured: runs
  // of zeros or ones after the top 53 bits (the rest's bits below the
  // limbs read), powers of two and their neighbours, limb boundaries.
  std::mt19937_64 rng(31);
  gmp_randclass gr(gmp_randinit_default);
  gr.seed(31);
  std::uniform_int_distribution<int> len(0, 1100), gap(0, 300), pick(0, 7);
  std::vector<mpz_class> cases;
  for (int b : {0, 1, 52, 53, 54, 63, 64, 65, 106, 107, 127, 128, 129, 191, 192, 193, 255, 256, 257, 320}) {
    mpz_class p2;
    mpz_ui_pow_ui(p2.get_mpz_t(), 2, static_cast<unsigned long>(b));
    cases.insert(cases.end(), {p2, p2 - 1, p2 + 1, -p2, 1 - p2});
  }
  for (int t = 0; t < 20000; ++t) {
    const int bits = len(rng);
    mpz_class z = bits == 0 ? mpz_class(0) : mpz_class(gr.get_z_bits(static_cast<mp_bitcnt_t>(bits)));
    const int kind = pick(rng);
    if (kind == 1 || kind == 2) {  // 53 bits, a gap of zeros (or ones), then random bits
      const int g = gap(rng), tail = len(rng) % 200;
      mpz_class head = gr.get_z_bits(53) | (mpz_class(1) << 52), low = gr.get_z_bits(static_cast<mp_bitcnt_t>(tail));
      z = (head << static_cast<mp_bitcnt_t>(g + tail)) + low;
      if (kind == 2) z += ((mpz_class(1) << static_cast<mp_bitcnt_t>(g)) - 1) << static_cast<mp_bitcnt_t>(tail);
    }
    if (pick(rng) < 4) z = -z;
    cases.push_back(z);
  }
  mpz_class tmp;
  for (const mpz_class& z : cases) {
    const scaled_ball a = ball_of(z, tmp), b = ball_of_by_gmp(z, tmp);
    ASSERT_EQ(a.e, b.e) << z;
    ASSERT_EQ(std::memcmp(&a.b, &b.b, sizeof a.b), 0) << z << ": " << a.b.hi << " " << a.b.lo << " " << a.b.r;
    // The ball holds z 2^-e, its top word is z's top 53 bits, and the
    // radius is about 2^-104 of it.
    const mpq_class x = mpq_class(z) / pow2(static_cast<int>(a.e));
    EXPECT_TRUE(encloses(a.b, x)) << z;
    if (a.e > 0) EXPECT_LT(abs(x - mpq_class(a.b.hi)), 1) << z;
    EXPECT_LE(a.b.r, 0x1p-103 * std::fabs(a.b.hi) + 0x1p-1059) << z;
    // enclose (field.hpp, also read from the limbs): z 2^shift between its
    // ends, which are one double or two neighbours.
    for (const long shift : {0L, -40L, 25L}) {
      if (sgn(z) != 0 && static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)) + shift > 1000) continue;  // beyond binary64
      const std::pair<double, double> i = [&] {
        const nearest_rounding nearest;
        return enclose(z, shift);
      }();
      const mpq_class v = mpq_class(z) * pow2(static_cast<int>(shift));
      ASSERT_LE(mpq_class(i.first), v) << z << " " << shift;
      ASSERT_GE(mpq_class(i.second), v) << z << " " << shift;
      EXPECT_TRUE(i.first == i.second ? mpq_class(i.first) == v : std::nextafter(i.first, HUGE_VAL) == i.second)
          << z << " " << shift;
    }
  }
}

TEST(dw_ball, faithful_roundings_are_faithful_for_every_real_in_the_ball) {
  std::mt19937_64 rng(29);
  std::uniform_int_distribution<int> expo(-1000, 1000), rad(56, 120), pick(0, 3);
  std::uniform_real_distribution<double> mant(0.5, 1);
  int given = 0, trials = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double h = std::ldexp(mant(rng), expo(rng)) * (pick(rng) < 2 ? -1 : 1);
    const double u = std::ldexp(1.0, std::ilogb(h) - 52);  // ulp(h)
    dw_ball b{h, 0, 0};
    switch (pick(rng)) {  // low words up to half an ulp, the rounding boundary itself included
      case 0: b.lo = 0.5 * u; break;
      case 1: b.lo = -0.5 * u; break;
      case 2: b.lo = 0.4999 * u; break;
      default: b.lo = std::ldexp(mant(rng), std::ilogb(u) - 10); break;
    }
    b.r = std::ldexp(std::fabs(h), -rad(rng));
    ++trials;
    const std::optional<double> c = faithful_double(b);
    if (!c) continue;
    ++given;
    const mpq_class below(std::nextafter(*c, -HUGE_VAL)), above(std::nextafter(*c, HUGE_VAL));
    const mpq_class v = centre(b), r(b.r);
    for (const mpq_class& x : {mpq_class(v - r), v, mpq_class(v + r)}) {
      EXPECT_LT(below, x) << trial;
      EXPECT_LT(x, above) << trial;
    }
  }
  EXPECT_GT(given, trials / 2);  // radii below 2^-56 of the value: most are decided
}

TEST(dw_ball, nearest_roundings_are_every_real_of_the_ball_rounded_to_nearest) {
  // round_to_nearest(b) = c claims that every real of the ball rounds to c;
  // checked by rounding its centre and both ends (rationals) to 53 bits.
  std::mt19937_64 rng(37);
  std::uniform_int_distribution<int> expo(-1000, 1000), rad(56, 120), pick(0, 4);
  std::uniform_real_distribution<double> mant(0.5, 1);
  auto rounded = [](const mpq_class& x) {
    mpfr_t t;
    mpfr_init2(t, 53);
    mpfr_set_q(t, x.get_mpq_t(), MPFR_RNDN);
    const double d = mpfr_get_d(t, MPFR_RNDN);  // exact: 53 bits, in range
    mpfr_clear(t);
    return d;
  };
  int given = 0, trials = 0, ties_refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // Powers of two among the centres: their gap below is half the one above.
    const double h = (pick(rng) == 0 ? std::ldexp(1.0, expo(rng)) : std::ldexp(mant(rng), expo(rng))) *
                     (pick(rng) < 2 ? -1 : 1);
    const double u = std::ldexp(1.0, std::ilogb(h) - 52);  // ulp(h), the gap above |h|
    dw_ball b{h, 0, 0};
    const int kind = pick(rng);
    switch (kind) {  // low words up to half an ulp: the rounding ties themselves included
      case 0: b.lo = 0.5 * u; break;
      case 1: b.lo = -0.25 * u; break;  // a tie below a power of two
      case 2: b.lo = 0.4999 * u; break;
      default: b.lo = std::ldexp(mant(rng), std::ilogb(u) - 1 - pick(rng) * 10) * (pick(rng) < 2 ? -1 : 1); break;
    }
    b.r = kind < 2 && pick(rng) < 2 ? 0 : std::ldexp(std::fabs(h), -rad(rng));
    ++trials;
    const std::optional<double> c = round_to_nearest(b);
    const mpq_class v = centre(b), r(b.r);
    if (!c) {
      if (b.r == 0 && rounded(v) != h) ++ties_refused;  // a tie that rounds away from h
      continue;
    }
    ++given;
    for (const mpq_class& x : {mpq_class(v - r), v, mpq_class(v + r)}) EXPECT_EQ(rounded(x), *c) << trial;
  }
  EXPECT_GT(given, trials / 3);
  EXPECT_GT(ties_refused, 100);
}

// The balls' arctangent (dw_atan.hpp): the printed angles' second stage.

namespace {

/// atan(sqrt(x)) 180 / pi for a rational x >= 0, bounded at 300 bits with
/// directed rounding (each step monotone increasing): [lo, hi] as rationals.
std::array<mpq_class, 2> degrees_of_sqrt(const mpq_class& x) {
  std::array<mpq_class, 2> out;
  const mpfr_rnd_t dir[2] = {MPFR_RNDD, MPFR_RNDU};
  for (int s = 0; s < 2; ++s) {
    mpfr_t t, pi;
    mpfr_inits2(300, t, pi, (mpfr_ptr) nullptr);
    mpfr_set_q(t, x.get_mpq_t(), dir[s]);
    mpfr_sqrt(t, t, dir[s]);
    mpfr_atan(t, t, dir[s]);
    mpfr_mul_ui(t, t, 180, dir[s]);
    mpfr_const_pi(pi, dir[1 - s]);
    mpfr_div(t, t, pi, dir[s]);
    mpfr_get_q(out[static_cast<std::size_t>(s)].get_mpq_t(), t);
    mpfr_clears(t, pi, (mpfr_ptr) nullptr);
  }
  return out;
}

/// The ball holds the whole of [lo, hi].
bool holds(const dw_ball& z, const std::array<mpq_class, 2>& b) {
  const mpq_class c = centre(z), r(z.r);
  return c - r <= b[0] && b[1] <= c + r;
}

}  // namespace

TEST(dw_atan, encloses_the_arctangent_in_degrees_for_every_real_of_the_ball) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> unit(0, 1), mant(1, 2);
  std::uniform_int_distribution<int> pick(0, 5), rad(60, 110), expo(-1700, 1700), k(0, 64);
  int decided = 0, trials = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const int mode = concur::test::rounding_modes[trial % 4];
    dw_ball t;
    switch (pick(rng)) {
      case 0: t.hi = unit(rng); break;
      case 1: t.hi = (k(rng) % 64 + 0.5) / 64; break;  // halfway between table points: |r| largest
      case 2: t.hi = std::nextafter(1.0, trial % 2 ? 0.0 : 2.0); break;
      case 3: t.hi = std::ldexp(mant(rng), -8 - std::abs(expo(rng)) % 60); break;  // small: no reduction
      default: t.hi = unit(rng); t.lo = std::ldexp(mant(rng), std::ilogb(t.hi) - 55); break;
    }
    if (trial % 3 == 0) t.r = std::ldexp(t.hi, -rad(rng));
    ++trials;
    const dw_ball a = nearest(mode, [&] { return dw_atan_degrees(t); });
    ASSERT_TRUE(a.finite()) << trial << " t = " << t.hi << " " << t.lo << " " << t.r;
    const mpq_class v = centre(t), r(t.r);
    for (const mpq_class& x : {mpq_class(v - r), v, mpq_class(v + r)}) {
      if (x < 0) continue;
      EXPECT_TRUE(holds(a, degrees_of_sqrt(x * x))) << trial << " t = " << t.hi;
    }
    // Narrow enough to round faithfully whenever t is narrow: Q's 2^-50
    // times z <= 2^-14 dominates (about 2^-61 of the angle when t is about
    // 1/128, where nothing is reduced); faithful needs below 2^-54.
    if (t.r <= 0x1p-100 * t.hi) {
      EXPECT_LE(a.r, 0x1p-58 * std::fabs(a.hi)) << trial;
      decided += faithful_double(a).has_value();
    }
  }
  EXPECT_GT(decided, trials / 2);
  // Through tan^2 = x 2^e, both sides of 1 and far out.
  for (int trial = 0; trial < 3000; ++trial) {
    const int mode = concur::test::rounding_modes[trial % 4];
    const long e = trial < 100 ? trial - 50 : expo(rng);
    dw_ball x{mant(rng), 0, 0};
    if (trial % 2) x.lo = std::ldexp(mant(rng), -56);
    if (trial % 3 == 0) x.r = std::ldexp(x.hi, -rad(rng));
    const dw_ball a = nearest(mode, [&] { return dw_atan_sqrt_degrees(x, e); });
    ASSERT_TRUE(a.finite()) << trial << " e = " << e;
    const mpq_class v = centre(x), r(x.r);
    for (const mpq_class& y : {mpq_class(v - r), v, mpq_class(v + r)}) {
      mpq_class s = y;
      if (e >= 0) mpq_mul_2exp(s.get_mpq_t(), s.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
      else mpq_div_2exp(s.get_mpq_t(), s.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
      EXPECT_TRUE(holds(a, degrees_of_sqrt(s))) << trial << " e = " << e;
    }
  }
}

TEST(dw_atan, angles_that_are_doubles_round_to_themselves) {
  const nearest_rounding n;
  // tan^2 = 1, 3, 1/3: 45, 60 and 30 degrees exactly; 0 exactly.
  EXPECT_EQ(faithful_double(dw_atan_sqrt_degrees(dw_exact(1), 0)), 45.0);
  EXPECT_EQ(faithful_double(dw_atan_sqrt_degrees(dw_exact(3), 0)), 60.0);
  EXPECT_EQ(faithful_double(dw_atan_sqrt_degrees(dw_exact(1) / dw_exact(3), 0)), 30.0);
  EXPECT_EQ(faithful_double(dw_atan_sqrt_degrees(dw_exact(0.75), 2)), 60.0);  // 3 as 0.75 2^2
  EXPECT_TRUE(dw_atan_sqrt_degrees(dw_ball{}, 0).exact_zero());
  // Far out: 90 within the double's resolution.
  EXPECT_EQ(faithful_double(dw_atan_sqrt_degrees(dw_exact(1.5), 1900)), 90.0);
  // Too close to 0 for the balls: left to the next stage, never a wrong double.
  EXPECT_FALSE(dw_atan_sqrt_degrees(dw_exact(1.5), -1900).finite());
  // A ball that straddles 0 decides nothing.
  EXPECT_FALSE(dw_atan_sqrt_degrees(dw_ball{1e-20, 0, 1e-19}, 0).finite());
}

// MPFR intervals of integers and sums written in place (the ladder's frame):
// against exact rationals.
TEST(mp_interval, integers_and_sums_enclose_their_exact_values) {
  std::mt19937_64 rng(43);
  std::uniform_int_distribution<int> bits(1, 200), sign(0, 1);
  int exact = 0, rounded = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    mpz_class z[2];
    for (mpz_class& x : z) {  // a random integer below 2^n
      const int n = bits(rng);
      x = 0;
      for (int w = 0; w < n; w += 64) x = (x << 64) + mpz_class(std::to_string(rng()));
      x >>= (n + 63) / 64 * 64 - n;
      if (sign(rng)) x = -x;
    }
    const mp_interval a = mp_interval::of(z[0], 64), b = mp_interval::of(z[1], 64);
    // of(z): [RD(z), RU(z)], a point exactly when z fits in 64 bits.
    const mpq_class lo = exact_value(a.lo()), hi = exact_value(a.hi());
    EXPECT_LE(lo, mpq_class(z[0])) << z[0];
    EXPECT_GE(hi, mpq_class(z[0])) << z[0];
    if (lo == hi) {
      EXPECT_EQ(lo, mpq_class(z[0]));
      ++exact;
    } else {
      mpfr_t next;
      mpfr_init2(next, 64);
      mpfr_set(next, a.lo(), MPFR_RNDN);
      mpfr_nextabove(next);
      EXPECT_EQ(mpfr_cmp(next, a.hi()), 0) << z[0];  // the tightest enclosure
      mpfr_clear(next);
      ++rounded;
    }
    // assign_sum: a + b and a - b enclosed, into an interval of another precision.
    for (const int s : {1, -1}) {
      mp_interval c(128);
      c.assign_sum(a, b, s);
      EXPECT_EQ(c.precision(), 64);
      const mpq_class want = s > 0 ? mpq_class(z[0] + z[1]) : mpq_class(z[0] - z[1]);
      EXPECT_LE(exact_value(c.lo()), want) << z[0] << " " << s << " " << z[1];
      EXPECT_GE(exact_value(c.hi()), want) << z[0] << " " << s << " " << z[1];
      // and no wider than the sum of the inputs' hulls, rounded outward once.
      const mpq_class hull_lo = exact_value(a.lo()) + (s > 0 ? exact_value(b.lo()) : mpq_class(-exact_value(b.hi())));
      const mpq_class hull_hi = exact_value(a.hi()) + (s > 0 ? exact_value(b.hi()) : mpq_class(-exact_value(b.lo())));
      EXPECT_GE(exact_value(c.lo()), hull_lo - abs(hull_lo) * pow2(-62));
      EXPECT_LE(exact_value(c.hi()), hull_hi + abs(hull_hi) * pow2(-62));
    }
  }
  EXPECT_GT(exact, 300);
  EXPECT_GT(rounded, 300);
}

// The canonical witness's unit rows from double-word balls
// (canonical_witness.hpp): each grid point claimed is that of every real of
// the ball, and on the generated corpora the balls' rows are the MPFR
// enclosures' rows wherever both fix them.
TEST(canonical_witness, ball_grid_points_are_those_of_every_real_of_the_ball) {
  std::mt19937_64 rng(47);
  std::uniform_int_distribution<int> pick(0, 5), rad(60, 200), off(40, 110), bits_of(20, 52);
  std::uniform_real_distribution<double> uni(-2, 2);
  auto grid_of = [](const mpq_class& x, int bits) {  // floor(x 2^bits + 1/2), exactly
    mpq_class y = x * pow2(bits) + mpq_class(1, 2);
    mpz_class f;
    mpz_fdiv_q(f.get_mpz_t(), y.get_num_mpz_t(), y.get_den_mpz_t());
    return f;
  };
  int given = 0, near_edge = 0, must = 0, trials = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const int bits = pick(rng) == 0 ? 52 : bits_of(rng);
    double h;
    const int kind = pick(rng);
    if (kind <= 2) {  // beside a cell's edge (k + 1/2) 2^-bits, by 2^-off of a cell, or on it
      const double k = std::floor(std::ldexp(uni(rng), bits));
      const double edge = std::ldexp(k + 0.5, -bits);
      h = kind == 0 ? edge : edge + std::ldexp(uni(rng), -bits - off(rng) + 50);
      if (!(std::fabs(h) <= 2)) continue;
      ++near_edge;
    } else if (kind == 3) {
      h = pick(rng) < 3 ? 1.0 : -1.0;  // unit coordinates: y = 2^bits, the largest
    } else {
      h = uni(rng);
    }
    const double u = h == 0 ? 0x1p-1074 : std::ldexp(1.0, std::ilogb(h) - 52);
    dw_ball b{h, 0, 0};
    switch (pick(rng)) {
      case 0: b.lo = 0.5 * u; break;
      case 1: b.lo = -0.5 * u; break;
      case 2: b.lo = 0; break;
      default: b.lo = std::ldexp(uni(rng), std::ilogb(u) - 2); break;
    }
    b.r = pick(rng) == 0 ? 0 : std::ldexp(1.0, -rad(rng));
    ++trials;
    const mpq_class v = centre(b), r(b.r);
    const mpz_class k_lo = grid_of(v - r, bits), k_hi = grid_of(v + r, bits);
    // Every real of the ball has one grid point, more than 2^-46 of a cell
    // from the edges: the stage must see it (its margin is 2^-48 of a cell),
    // hi on an edge included (the low word decides the cell).
    const mpq_class cell = pow2(-bits), margin = cell * pow2(-46);
    const bool clear = k_lo == k_hi && grid_of(v - r - margin, bits) == k_lo && grid_of(v + r + margin, bits) == k_lo;
    const std::optional<double> c = grid_point(b, bits);
    if (clear) {
      ++must;
      EXPECT_TRUE(c.has_value()) << trial << " h " << b.hi << " lo " << b.lo << " r " << b.r << " bits " << bits;
    }
    if (!c) continue;
    ++given;
    EXPECT_EQ(k_lo, k_hi) << trial << " bits " << bits;
    EXPECT_EQ(mpq_class(*c), mpq_class(k_lo) * pow2(-bits)) << trial << " bits " << bits;
  }
  EXPECT_GT(near_edge, 15000);
  EXPECT_GT(must, trials / 3);
  EXPECT_LT(given, trials);  // some balls straddle an edge
}

TEST(canonical_witness, ball_rows_are_the_mpfr_rows) {
  const std::array<bool, 6> none{};
  int compared = 0, balls_only = 0, mpfr_only = 0, near_rows = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const concur::grasp& g : concur::generate(kind, 150, 19)) {
      const prepared p(g);
      if (!p.all_sectors_exist()) continue;
      const dw_setup* d = p.dw();
      if (!d) continue;
      const six_rows<mp_interval> mrows = internal_force_rows(p.mp_frame());
      for (const int bits : {32, 52}) {
        const unit_rows from_balls = unit_rows_by_balls(d->f, bits, none);
        const unit_rows from_mpfr = unit_rows_by_mpfr(mrows, bits, none);
        for (std::size_t r = 0; r < 6; ++r) {
          if (from_balls[r] && from_mpfr[r]) {
            for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ((*from_balls[r])[t], (*from_mpfr[r])[t]) << r;
            ++compared;
            if (kind == concur::generate_kind::near) ++near_rows;
          } else if (from_balls[r]) {
            ++balls_only;
          } else if (from_mpfr[r]) {
            ++mpfr_only;
          }
        }
      }
    }
  EXPECT_GT(compared, 2500);
  EXPECT_GT(near_rows, 1000);
  EXPECT_EQ(balls_only, 0);          // MPFR's 320 bits fix whatever the balls' 106 do
  EXPECT_LE(mpfr_only, compared / 100);  // and the balls nearly all of them (none, when written)
}
