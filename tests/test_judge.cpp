// The paper's application example, judged through the JSON reader.  Expected
// values come from the errata (docs/design.md), derived independently of concur:
// (a) all normals lie in the plane z = 0, so delta_i = 0 and psi_i = alpha = 20
// deg, and the criterion fails at Step 4; (b) all delta_i exceed 20 deg; (c)
// all delta_i are about 52.4 deg.
#include <concur/io.hpp>
#include <concur/judge.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace {

std::vector<concur::judge_result> paper() {
  std::ifstream in(CONCUR_EXAMPLES_DIR "/data/paper_ellipsoid.jsonl");
  std::vector<concur::judge_result> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(concur::judge(concur::parse_grasp(line)));
  return out;
}

}  // namespace

TEST(paper_example, configurations_a_b_c) {
  const auto r = paper();
  ASSERT_EQ(r.size(), 3u);
  for (const auto& s : r[0].sectors) {
    EXPECT_TRUE(s.exists);
    EXPECT_NEAR(s.delta_deg, 0.0, 1e-12);
    EXPECT_NEAR(*s.half_angle_deg, 20.0, 1e-12);
  }
  EXPECT_FALSE(r[0].criterion.verdict);
  EXPECT_EQ(r[0].criterion.failed_step, 4);
  for (const auto& s : r[1].sectors) {
    EXPECT_FALSE(s.exists);
    EXPECT_GT(s.delta_deg, 20.0);
  }
  EXPECT_EQ(r[1].criterion.failed_step, 1);
  // (c): the three points share y = 2 sqrt3, so K is along y and
  // tan delta_i = |n_y| / |(n_x, n_z)|; with n = 144 * -(x/9, y/16, z/9) that is
  // 18 sqrt3 / 24 for all three contacts (|(n_x, n_z)| = 24 for each).
  for (const auto& s : r[2].sectors) {
    EXPECT_FALSE(s.exists);
    EXPECT_NEAR(s.delta_deg, std::atan(18 * std::sqrt(3.0) / 24) * 180 / 3.14159265358979323846, 1e-9);
  }
  EXPECT_EQ(r[2].criterion.failed_step, 1);
}

#include <concur/generate.hpp>

TEST(judge_fast, agrees_with_the_default_path_on_every_field_it_decides) {
  std::vector<concur::grasp> grasps = concur::generate(concur::generate_kind::random, 150, 4);
  for (auto kind : {concur::generate_kind::degenerate, concur::generate_kind::near})
    for (const auto& g : concur::generate(kind, 75, 4)) grasps.push_back(g);
  int polygons = 0;
  for (const auto& g : grasps) {
    const auto a = concur::judge(g), b = concur::judge(g, concur::judge_settings{false});
    EXPECT_EQ(a.criterion.verdict, b.criterion.verdict);
    EXPECT_EQ(a.exists(), b.exists());
    EXPECT_EQ(a.polygons.concurrent.kind, b.polygons.concurrent.kind);
    EXPECT_EQ(a.polygons.concurrent.bounded, b.polygons.concurrent.bounded);
    EXPECT_EQ(a.polygons.equilibrium.kind, b.polygons.equilibrium.kind);
    EXPECT_EQ(a.polygons.cross_check.agree, b.polygons.cross_check.agree);
    EXPECT_EQ(a.forces.force_closure, b.forces.force_closure);
    ASSERT_EQ(a.polygons.concurrent.vertices.size(), b.polygons.concurrent.vertices.size());
    if (a.polygons.concurrent.area) {
      ++polygons;
      ASSERT_TRUE(b.polygons.concurrent.area.has_value());
      EXPECT_NEAR(*a.polygons.concurrent.area, *b.polygons.concurrent.area, 1e-9 * (1 + *a.polygons.concurrent.area));
    }
  }
  EXPECT_GT(polygons, 30);
}
