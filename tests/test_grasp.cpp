#include <concur/grasp.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
