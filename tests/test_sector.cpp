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

// The pyramid model (docs/pyramids.md), hand-derived in the plane z = 0 of
// contacts (0,0), (1,0), (0,1) (K = +z).
namespace {

concur::grasp with_first_pyramid(std::vector<concur::vector_3> edges) {
  concur::contact c{{0, 0, 0}, {1, 1, 0}, std::nullopt};
  c.edges = std::move(edges);
  return concur::grasp({c, planar(1, 0, -1, 0), planar(0, 1, 0, -1)}, q(1, 2));
}

}  // namespace

TEST(sector, pyramid_wedge_boundaries_are_exact) {
  // Edges n +- z and n +- (1,-1,0)/2 (scaled by 2): the wedge spans
  // (3,1,0) to (1,3,0), half-angle atan(1/2) = the cone's at mu = 1/2.
  auto s = concur::frictional_sectors(with_first_pyramid({{2, 2, 1}, {2, 2, -1}, {3, 1, 0}, {1, 3, 0}}));
  ASSERT_TRUE(s[0].exists);
  EXPECT_EQ(s[0].pyramid_edges, 4u);
  ASSERT_TRUE(s[0].boundary.has_value());
  EXPECT_EQ((*s[0].boundary)[0], (concur::vector_3{3, 1, 0}));
  EXPECT_EQ((*s[0].boundary)[1], (concur::vector_3{1, 3, 0}));
  EXPECT_NEAR(*s[0].half_angle_deg, deg(std::atan(0.5)), 1e-12);
  EXPECT_NEAR(*s[0].cone_half_angle_deg, deg(std::atan(0.5)), 1e-12);
  EXPECT_EQ(s[1].pyramid_edges, 0u);  // circular contacts beside it are untouched
  EXPECT_FALSE(s[1].boundary.has_value());
  // No in-plane edge: the crossings of (3,1,+-1) and (1,3,+-1) with the plane.
  s = concur::frictional_sectors(with_first_pyramid({{3, 1, 1}, {3, 1, -1}, {1, 3, 2}, {1, 3, -2}}));
  ASSERT_TRUE(s[0].exists);
  EXPECT_EQ((*s[0].boundary)[0], (concur::vector_3{3, 1, 0}));
  EXPECT_EQ((*s[0].boundary)[1], (concur::vector_3{1, 3, 0}));
  // A narrower inscribed pyramid: smaller than the cone's half-angle.
  s = concur::frictional_sectors(with_first_pyramid({{20, 20, 7}, {20, 20, -7}, {25, 15, 7}, {25, 15, -7}}));
  ASSERT_TRUE(s[0].exists);
  EXPECT_EQ((*s[0].boundary)[0], (concur::vector_3{5, 3, 0}));
  EXPECT_EQ((*s[0].boundary)[1], (concur::vector_3{1, 1, 0}));
  EXPECT_NEAR(*s[0].half_angle_deg, deg(std::atan2(1.0, 4.0)) / 2, 1e-12);  // the angle of (5,3) to (1,1), halved
}

TEST(sector, pyramid_touching_the_plane_is_tangent) {
  // Along one edge, along a face, and not at all (every edge above the plane).
  auto s = concur::frictional_sectors(with_first_pyramid({{1, 1, 1}, {2, 1, 0}, {1, 2, 1}, {1, 1, 2}}));
  EXPECT_FALSE(s[0].exists);
  EXPECT_TRUE(s[0].tangent);
  EXPECT_EQ(s[0].tie, concur::tie_level::exact);
  s = concur::frictional_sectors(with_first_pyramid({{2, 1, 0}, {1, 2, 0}, {1, 1, 1}}));
  EXPECT_FALSE(s[0].exists);
  EXPECT_TRUE(s[0].tangent);
  s = concur::frictional_sectors(with_first_pyramid({{2, 1, 1}, {1, 2, 1}, {1, 1, 1}}));
  EXPECT_FALSE(s[0].exists);
  EXPECT_FALSE(s[0].tangent);
  // A hair below the plane on one edge: the sector exists (a near tie).
  const rational hair = rational(1) / rational(mpz_class("1000000000000000000000000000000"));
  s = concur::frictional_sectors(with_first_pyramid({{2, 1, -hair}, {1, 2, 1}, {1, 1, 1}}));
  EXPECT_TRUE(s[0].exists);
  EXPECT_EQ(s[0].tie, concur::tie_level::near);
}

TEST(sector, invalid_pyramids_name_the_field) {
  auto message = [](std::vector<concur::vector_3> edges) {
    try {
      with_first_pyramid(std::move(edges));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{2, 2, 1}, {2, 2, -1}}).rfind("contacts[0].edges: a pyramid needs 3 to 64 edges, got 2", 0), 0u);
  EXPECT_EQ(message({{2, 2, 1}, {2, 2, -1}, {-1, 0, 0}}).rfind("contacts[0].edges[2]: edge (-1, 0, 0) does not point", 0), 0u);
  EXPECT_EQ(message({{1, 0, 0}, {0, 1, 0}, {1, 1, 0}}).rfind("contacts[0].edges: the edges lie in one plane", 0), 0u);
  EXPECT_EQ(message({{2, 2, 1}, {0, 0, 0}, {1, 2, 0}}).rfind("contacts[0].edges[1]: edge must be non-zero", 0), 0u);
  // Parallel edges are fine when others leave their plane.
  EXPECT_EQ(message({{1, 1, 0}, {2, 2, 0}, {1, 0, 1}, {0, 1, 1}}), "accepted");
  // ... and not when they do not: (0,1,-1) = (1,1,0) - (1,0,1) lies in the plane of the others.
  EXPECT_EQ(message({{1, 1, 0}, {2, 2, 0}, {1, 0, 1}, {0, 1, -1}}).rfind("contacts[0].edges: the edges lie in one plane", 0), 0u);
}

TEST(sector, reversed_normals_reverse_the_edges) {
  const concur::grasp g = with_first_pyramid({{2, 2, 1}, {2, 2, -1}, {3, 1, 0}, {1, 3, 0}});
  const concur::grasp r = concur::with_normals_reversed(g);
  EXPECT_EQ(r[0].edges[0], (concur::vector_3{-2, -2, -1}));
  EXPECT_EQ(concur::with_normals_reversed(r)[0].edges, g[0].edges);
}
