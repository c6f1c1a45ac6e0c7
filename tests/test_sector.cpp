// Frictional sectors: existence, tangency and angles on hand-derived cases.
#include <concur/sector.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "support.hpp"

using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

const double pi = 3.14159265358979323846;
double deg(double rad) { return rad * 180 / pi; }

concur::grasp with_first_normal(concur::vector_3 n, rational mu) {
  return concur::grasp({concur::contact{{0, 0, 0}, n, std::nullopt}, planar(1, 0, -1, 0), planar(0, 1, 0, -1)}, mu);
}

}  // namespace

TEST(sector, tangent_case_is_exact) {
  // Plane z = 0, normal (4, 0, 3): tan delta = 3/4, so mu = 3/4 gives D = 0.
  auto s = concur::frictional_sectors(with_first_normal({4, 0, 3}, q(3, 4)));
  EXPECT_FALSE(s[0].exists);
  EXPECT_TRUE(s[0].tangent);
  EXPECT_FALSE(s[0].half_angle_deg.has_value());
  EXPECT_NEAR(s[0].delta_deg, deg(std::atan(0.75)), 1e-12);
  // A hair either side of the tangent coefficient.
  const rational hair = rational(1) / rational(mpz_class("1000000000000000000000000000000"));
  s = concur::frictional_sectors(with_first_normal({4, 0, 3}, q(3, 4) + hair));
  EXPECT_TRUE(s[0].exists);
  EXPECT_FALSE(s[0].tangent);
  s = concur::frictional_sectors(with_first_normal({4, 0, 3}, q(3, 4) - hair));
  EXPECT_FALSE(s[0].exists);
  EXPECT_FALSE(s[0].tangent);
  // Length of the normal does not matter.
  s = concur::frictional_sectors(with_first_normal({q(4, 7), 0, q(3, 7)}, q(3, 4)));
  EXPECT_TRUE(s[0].tangent);
}

TEST(sector, half_angle_follows_the_corrected_eq4) {
  // cos psi = cos alpha / cos delta with tan alpha = 1, tan delta = 3/4:
  // cos psi = (1/sqrt 2) / (4/5).
  auto s = concur::frictional_sectors(with_first_normal({4, 0, 3}, q(1)));
  ASSERT_TRUE(s[0].exists);
  EXPECT_NEAR(*s[0].half_angle_deg, deg(std::acos((1 / std::sqrt(2.0)) / 0.8)), 1e-9);
  // delta = 0 gives psi = alpha (the paper's printed second form would give 90 deg).
  EXPECT_NEAR(*s[1].half_angle_deg, 45.0, 1e-12);
  EXPECT_NEAR(s[1].delta_deg, 0.0, 1e-12);
}

TEST(sector, normal_along_the_plane_normal_or_frictionless) {
  auto s = concur::frictional_sectors(with_first_normal({0, 0, -5}, q(100)));
  EXPECT_FALSE(s[0].exists);
  EXPECT_FALSE(s[0].tangent);
  EXPECT_DOUBLE_EQ(s[0].delta_deg, 90.0);
  // mu = 0: the cone is one ray; in the plane it is tangent, out of it absent.
  s = concur::frictional_sectors(with_first_normal({1, 1, 0}, q(0)));
  EXPECT_TRUE(s[0].tangent);
  EXPECT_FALSE(s[0].exists);
  s = concur::frictional_sectors(with_first_normal({1, 1, 1}, q(0)));
  EXPECT_FALSE(s[0].tangent);
  EXPECT_FALSE(s[0].exists);
}

TEST(sector, per_contact_mu_is_used) {
  const concur::grasp g({concur::contact{{0, 0, 0}, {4, 0, 3}, q(3, 4)}, planar(1, 0, -1, 0), planar(0, 1, 0, -1)},
                        q(2));
  const auto s = concur::frictional_sectors(g);
  EXPECT_TRUE(s[0].tangent);
  EXPECT_NEAR(*s[1].half_angle_deg, deg(std::atan(2.0)), 1e-12);
}
