// Grasp validation, number reading and rounding to doubles.
#include <concur/grasp.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "support.hpp"

using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// Whether parse_rational(text) is `magnitude` in lowest terms, negated when
/// the text starts with '-', with a positive denominator (the gcd of the
/// parsed numerator and denominator is 1).
::testing::AssertionResult reads_as(const std::string& text, rational magnitude) {
  magnitude.canonicalize();
  const rational expected = text[0] == '-' ? rational(-magnitude) : magnitude;
  const rational got = concur::parse_rational(text, "f");
  mpz_class g;
  mpz_gcd(g.get_mpz_t(), got.get_num_mpz_t(), got.get_den_mpz_t());
  if (got == expected && sgn(got.get_den()) > 0 && g == 1) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text << " read as " << got.get_str() << ", expected " << expected.get_str();
}

}  // namespace

TEST(parse_rational, exact_decimals_integers_and_fractions) {
  struct row {
    const char* text;
    rational expected;
  };
  const row rows[] = {
      {"0", q(0)},          {"-0", q(0)},           {"12", q(12)},           {"-12", q(-12)},
      {"+7", q(7)},         {"0.1", q(1, 10)},      {"-1.25", q(-5, 4)},     {"1e3", q(1000)},
      {"1E-3", q(1, 1000)}, {"2.5e+1", q(25)},      {".5", q(1, 2)},         {"5.", q(5)},
      {"3/4", q(3, 4)},     {"-6/8", q(-3, 4)},     {"0/5", q(0)},           {"0.000", q(0)},
  };
  for (const row& r : rows) EXPECT_EQ(concur::parse_rational(r.text, "f"), r.expected) << r.text;
  // 1e400 is fine as an exact decimal.
  mpz_class big;
  mpz_ui_pow_ui(big.get_mpz_t(), 10, 400);
  EXPECT_EQ(concur::parse_rational("1e400", "f"), rational(big));
}

TEST(parse_rational, rejects_non_numbers_naming_the_field) {
  for (const char* bad : {"", "-", "abc", "1/0", "1/", "/2", "1.2.3", "1e", "1e+", "0x10", "1 ", " 1", "nan",
                          "inf", "1/2/3", "1.5/2", "--1", "1e100001"}) {
    const std::string e = error_of([&] { concur::parse_rational(bad, "contacts[1].mu"); });
    EXPECT_NE(e.find("contacts[1].mu"), std::string::npos) << bad << " -> " << e;
    EXPECT_NE(e.find("not a number"), std::string::npos) << bad << " -> " << e;
  }
  EXPECT_NE(error_of([] { concur::parse_rational("1/0", "mu"); }).find("zero denominator"), std::string::npos);
}

TEST(nearest_double, rounds_correctly_including_ties_and_subnormals) {
  EXPECT_EQ(concur::nearest_double(q(1, 10), "f"), 0.1);
  EXPECT_EQ(concur::nearest_double(q(1, 3), "f"), 1.0 / 3.0);
  // 1 + 2^-53 is a tie between 1 and 1 + 2^-52: to even gives 1.
  rational tie = 1 + rational(1) / rational(mpz_class(1) << 53);
  EXPECT_EQ(concur::nearest_double(tie, "f"), 1.0);
  rational above = tie + rational(1) / rational(mpz_class(1) << 80);
  EXPECT_EQ(concur::nearest_double(above, "f"), 1.0 + std::ldexp(1.0, -52));
  // The smallest subnormal, and 3/4 of it rounding up to it.
  const rational tiny = rational(1) / rational(mpz_class(1) << 1074);
  EXPECT_EQ(concur::nearest_double(tiny, "f"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(concur::nearest_double(tiny * q(3, 4), "f"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(concur::nearest_double(tiny * q(1, 4), "f"), 0.0);
  mpz_class big;
  mpz_ui_pow_ui(big.get_mpz_t(), 10, 400);
  EXPECT_NE(error_of([&] { concur::nearest_double(rational(big), "mu"); }).find("mu"), std::string::npos);
}

TEST(grasp, doubles_are_taken_as_their_exact_binary_value) {
  const double pos[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 0.1, 0}};
  const double nor[3][3] = {{1, 1, 0}, {-1, 1, 0}, {0, -1, 0}};
  const concur::grasp g = concur::make_grasp(pos, nor, 0.5);
  EXPECT_NE(g[2].position[1], q(1, 10));
  EXPECT_EQ(g[2].position[1], rational(0.1));
  EXPECT_EQ(g[2].position[1].get_den(), mpz_class(1) << 55);  // 0.1 = 3602879701896397 / 2^55
}

TEST(grasp, bad_input_names_the_field_and_value) {
  const double pos[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  double nor[3][3] = {{1, 1, 0}, {-1, 1, 0}, {0, -1, 0}};
  EXPECT_NE(error_of([&] { concur::make_grasp(pos, nor, -0.5); }).find("mu: friction coefficient must be >= 0, got -1/2"),
            std::string::npos);
  nor[1][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of([&] { concur::make_grasp(pos, nor, 0.5); }).find("contacts[1].normal[2]"), std::string::npos);
  nor[1][2] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of([&] { concur::make_grasp(pos, nor, 0.5); }).find("must be finite, got inf"), std::string::npos);
  nor[1][0] = nor[1][1] = nor[1][2] = 0;
  EXPECT_NE(error_of([&] { concur::make_grasp(pos, nor, 0.5); }).find("contacts[1].normal: inward normal must be non-zero"),
            std::string::npos);

  using concur::contact;
  const std::string collinear = error_of([] {
    concur::grasp({planar(0, 0, 1, 0), planar(1, 1, 1, 0), planar(2, 2, 1, 0)}, q(1));
  });
  EXPECT_NE(collinear.find("contacts: positions (0, 0, 0), (1, 1, 0), (2, 2, 0) are coincident or collinear"),
            std::string::npos)
      << collinear;
  EXPECT_NE(error_of([] { concur::grasp({planar(0, 0, 1, 0), planar(0, 0, 1, 0), planar(2, 2, 1, 0)}, q(1)); })
                .find("coincident or collinear"),
            std::string::npos);
  EXPECT_NE(error_of([] { concur::grasp({planar(0, 0, 1, 0), planar(1, 0, 1, 0, q(-1, 3)), planar(0, 2, 1, 0)}, q(1)); })
                .find("contacts[1].mu: friction coefficient must be >= 0, got -1/3"),
            std::string::npos);
}

TEST(grasp, per_contact_friction_overrides_the_grasp) {
  const concur::grasp g({planar(0, 0, 1, 0), planar(1, 0, 1, 0, q(3, 4)), planar(0, 2, 1, 0)}, q(1, 2));
  EXPECT_EQ(g.friction_coefficient(0), q(1, 2));
  EXPECT_EQ(g.friction_coefficient(1), q(3, 4));
  EXPECT_EQ(g.friction_coefficient(), q(1, 2));
}

// Up to 19 significant digits the numerator is read in 64 bits and only 2s
// and 5s are cancelled; beyond, GMP's general path.  Either way the result is
// in lowest terms and equal to digits / 10^k reduced by GMP's gcd.
TEST(parse_rational, lowest_terms_at_the_64_bit_boundary_and_beyond) {
  const std::pair<const char*, rational> hand[] = {
      {"3.90625e-3", q(1, 256)},                 // 5^8 / 10^8: every 5 cancels
      {"1.024e-7", q(1, 9765625)},               // 2^10 / 10^10 = 1 / 5^10
      {"0.0000000000000000000000125", rational(mpz_class(1), mpz_class("80000000000000000000000"))},
      {"9999999999999999999", rational(mpz_class("9999999999999999999"))},    // 19 digits, 64 bits
      {"18446744073709551617", rational(mpz_class("18446744073709551617"))},  // 2^64 + 1: 20 digits
      {"-1500e-3", q(-3, 2)},                    // zeros at the end move into the scale
      {"000.000250", q(1, 4000)},                // and at the front change nothing
      {"12e18", rational(mpz_class("12000000000000000000"))},
  };
  for (const auto& [text, expected] : hand) EXPECT_EQ(concur::parse_rational(text, "f"), expected) << text;

  std::mt19937 rng(3);
  for (int n = 0; n < 20000; ++n) {
    const int len = 1 + static_cast<int>(rng() % 40), point = static_cast<int>(rng() % (len + 1));
    std::string digits;
    for (int k = 0; k < len; ++k) digits += static_cast<char>('0' + (rng() % 4 == 0 ? 0 : rng() % 10));
    const long exponent = static_cast<long>(rng() % 61) - 30;
    std::string text = (rng() % 2 ? "-" : "") + digits.substr(0, static_cast<std::size_t>(point)) + "." +
                       digits.substr(static_cast<std::size_t>(point));
    text += "e" + std::to_string(exponent);
    // Independently: digits / 10^(len - point - exponent), reduced by gcd.
    const long k = len - point - exponent;
    mpz_class num(digits, 10), p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(k < 0 ? -k : k));
    ASSERT_TRUE(reads_as(text, k >= 0 ? rational(num, p10) : rational(num * p10)));
  }
}

// p/q with up to 19 digits on each side is read in 64 bits and reduced by
// their gcd; beyond, GMP's general path.  Either way the result equals GMP's
// canonical p/q, in lowest terms with a positive denominator.
TEST(parse_rational, fractions_in_lowest_terms_at_the_64_bit_boundary_and_beyond) {
  const std::pair<const char*, rational> hand[] = {
      {"9999999999999999999/3", rational(mpz_class("3333333333333333333"))},  // 19 digits
      {"-9999999999999999998/9999999999999999999", -rational(mpz_class("9999999999999999998"),
                                                             mpz_class("9999999999999999999"))},
      {"18446744073709551616/2", rational(mpz_class("9223372036854775808"))},  // 2^64: 20 digits
      {"0000000000000000006/0000000000000000004", q(3, 2)},  // 19 digits, leading zeros
      {"-0/7", q(0)},
      {"0/0000000000000000001", q(0)},
      {"1/18446744073709551615", rational(mpz_class(1), mpz_class("18446744073709551615"))},
  };
  for (const auto& [text, expected] : hand) {
    const rational got = concur::parse_rational(text, "f");
    EXPECT_EQ(got, expected) << text;
    EXPECT_EQ(got.get_den() > 0, true) << text;
  }
  EXPECT_NE(error_of([] { concur::parse_rational("7/0000000000000000000", "mu"); }).find("zero denominator"),
            std::string::npos);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 20000; ++n) {
    auto digits = [&](int len) {
      std::string d;
      for (int k = 0; k < len; ++k) d += static_cast<char>('0' + (rng() % 4 == 0 ? 0 : rng() % 10));
      return d;
    };
    // Lengths around 19, and shared factors: both sides times the same small number.
    const std::uint64_t f = 1 + rng() % 1000;
    const std::string a = digits(1 + static_cast<int>(rng() % 22)), b0 = digits(1 + static_cast<int>(rng() % 22));
    const std::string b = b0.find_first_not_of('0') == std::string::npos ? b0 + "1" : b0;
    const mpz_class num = mpz_class(a, 10) * (n % 2 ? f : 1), den = mpz_class(b, 10) * (n % 2 ? f : 1);
    const std::string text = (rng() % 2 ? "-" : "") + num.get_str() + "/" + den.get_str();
    ASSERT_TRUE(reads_as(text, rational(num, den)));
  }
}

// Collinearity is first asked of a double filter; exactly collinear decimals
// (whose doubles are not collinear) must still be rejected, and nearly
// collinear ones accepted, at every magnitude.
TEST(grasp, collinear_positions_are_decided_exactly) {
  auto make = [](const std::array<std::array<rational, 3>, 3>& r) {
    std::array<concur::contact, 3> cs;
    for (int i = 0; i < 3; ++i) {
      for (int d = 0; d < 3; ++d) cs[i].position[d] = r[i][d];
      cs[i].inward_normal = {q(0), q(0), q(1)};
    }
    return concur::grasp(cs, q(1));
  };
  for (const long e : {-90L, -20L, -5L, 0L, 5L, 10L, 20L, 90L}) {
    mpz_class p;
    mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
    const rational s = e < 0 ? rational(mpz_class(1), p) : rational(p);
    // (0.1, 0.2, 0.3) t for t = 1, 2, 3: collinear; in doubles 0.1 + 0.2 != 0.3.
    const std::array<std::array<rational, 3>, 3> line = {
        {{q(1, 10) * s, q(2, 10) * s, q(3, 10) * s},
         {q(2, 10) * s, q(4, 10) * s, q(6, 10) * s},
         {q(3, 10) * s, q(6, 10) * s, q(9, 10) * s}}};
    EXPECT_NE(error_of([&] { make(line); }).find("collinear"), std::string::npos) << e;
    // Off the line by 10^-30 of the scale: a grasp.
    auto off = line;
    off[2][0] += q(1) * s / rational(mpz_class("1000000000000000000000000000000"));
    EXPECT_EQ(error_of([&] { make(off); }), "") << e;
  }
}

// The array and strided forms read the same doubles as the C-array form:
// row-major (3, 1), column-major with one contact per column (1, 3), and a
// padded layout (contacts 4 doubles apart).
TEST(grasp, make_grasp_from_std_array_and_strided_memory_reads_the_same_values) {
  const double p[3][3] = {{0, 0, 0.1}, {4, 0, 0}, {2, 4, -0.25}};
  const double n[3][3] = {{1, 1, 0}, {-1, 1, 1e-300}, {0, -1, 0}};
  const double own_mu[3] = {0.5, 1, 2};
  const concur::grasp ref = concur::make_grasp(p, n, 0.75, own_mu);
  auto same = [&](const concur::grasp& g) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(g[i].position, ref[i].position) << i;
      EXPECT_EQ(g[i].inward_normal, ref[i].inward_normal) << i;
      EXPECT_EQ(g.friction_coefficient(i), ref.friction_coefficient(i)) << i;
    }
    EXPECT_EQ(g.friction_coefficient(), ref.friction_coefficient());
  };
  std::array<std::array<double, 3>, 3> pa, na;
  double col_p[9], col_n[9], pad_p[12], pad_n[12];
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      pa[i][d] = p[i][d];
      na[i][d] = n[i][d];
      col_p[d * 3 + i] = p[i][d];  // column-major: contact i is column i
      col_n[d * 3 + i] = n[i][d];
      pad_p[i * 4 + d] = p[i][d];
      pad_n[i * 4 + d] = n[i][d];
    }
  const std::array<double, 3> mu_a = {0.5, 1, 2};
  same(concur::make_grasp(pa, na, 0.75, &mu_a));
  same(concur::make_grasp_strided(&p[0][0], &n[0][0], 3, 1, 0.75, own_mu));
  same(concur::make_grasp_strided(col_p, col_n, 1, 3, 0.75, own_mu));
  same(concur::make_grasp_strided(pad_p, pad_n, 4, 1, 0.75, own_mu));
  EXPECT_EQ(ref[0].position[2], rational(mpz_class(3602879701896397), mpz_class(1) << 55));  // 0.1 exactly
  // Bad values are named as in the C-array form.
  pad_n[4 + 1] = std::nan("");
  EXPECT_THROW(
      {
        try {
          concur::make_grasp_strided(pad_p, pad_n, 4, 1, 0.75);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("contacts[1].normal[1]"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}
