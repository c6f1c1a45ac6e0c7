// The float reference against the exact judge: equal on generic grasps, and
// the paper's printed Eq. (4) reproduces the paper's claim for configuration (a).
#include <concur/float_reference.hpp>
#include <concur/io.hpp>
#include <concur/judge.hpp>
#include <gtest/gtest.h>

#include <fstream>

#include "support.hpp"

namespace {

concur::float_reference::grasp approx(const concur::grasp& g) {
  concur::float_reference::grasp f;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      f.position[i][d] = g[i].position[d].get_d();
      f.inward_normal[i][d] = g[i].inward_normal[d].get_d();
    }
  f.mu = g.friction_coefficient().get_d();
  for (int i = 0; i < 3; ++i)
    if (g[i].friction_coefficient) f.contact_mu[i] = g[i].friction_coefficient->get_d();
  return f;
}

concur::grasp paper_a() {
  std::ifstream in(CONCUR_EXAMPLES_DIR "/data/paper_ellipsoid.jsonl");
  std::string line;
  std::getline(in, line);
  return concur::parse_grasp(line);
}

}  // namespace

TEST(float_reference, agrees_with_the_exact_judge_on_generic_grasps) {
  concur::test::random_grasps gen(31);
  int compared = 0, differ = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const concur::grasp g = gen.next();
    const auto e = concur::judge(g);
    const auto f = concur::float_reference::judge(approx(g));
    // Generic small-rational grasps are far from every tie: a disagreement
    // here would be a bug in one of the two implementations.
    if (e.exact_fallbacks > 0) continue;
    ++compared;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(e.sectors[i].exists, f.sectors[i].exists) << trial;
    EXPECT_EQ(e.criterion.verdict, f.verdict) << trial;
    if (e.criterion.permutations.size() == f.permutations.size())
      for (std::size_t m = 0; m < f.permutations.size(); ++m) {
        differ += e.criterion.permutations[m].inside != f.permutations[m].inside;
        EXPECT_EQ(e.criterion.permutations[m].inside, f.permutations[m].inside) << trial;
        EXPECT_EQ(e.criterion.permutations[m].boundary, f.permutations[m].boundary) << trial;
      }
  }
  EXPECT_GT(compared, 900);
  EXPECT_EQ(differ, 0);
}

TEST(float_reference, the_printed_eq4_reproduces_the_papers_claim_for_configuration_a) {
  const auto g = approx(paper_a());
  const auto corrected = concur::float_reference::judge(g);
  EXPECT_FALSE(corrected.verdict);  // as the exact judge says
  for (const auto& s : corrected.sectors) EXPECT_NEAR(s.half_angle_deg, 20.0, 1e-9);
  concur::float_reference::options paper;
  paper.formula = concur::float_reference::half_angle_formula::paper;
  const auto printed = concur::float_reference::judge(g, paper);
  for (const auto& s : printed.sectors) EXPECT_NEAR(s.half_angle_deg, 90.0, 1e-6);  // half-planes at delta = 0
  EXPECT_TRUE(printed.verdict);  // the paper's "TRUE"
}

TEST(float_reference, misses_exact_boundary_cases_the_exact_judge_certifies) {
  // The 3-4-5 grasp: every point of every P_ij lies exactly on the boundary of
  // S_k.  With mu and directions irrational in doubles, the float reference
  // sees them only through its epsilon; the exact judge counts 3 each.
  using concur::test::planar;
  using concur::test::q;
  const concur::grasp g({planar(0, 0, 2, 1), planar(6, 0, -2, 1), planar(3, 4, 0, -1, q(3, 4))}, q(1, 2));
  const auto e = concur::judge(g);
  for (const auto& p : e.criterion.permutations) EXPECT_EQ(p.boundary, 3);
  concur::float_reference::options tight;
  tight.epsilon = 0;  // no tolerance at all: rounding decides each tie
  const auto f = concur::float_reference::judge(approx(g), tight);
  int boundary = 0;
  for (const auto& p : f.permutations) boundary += p.boundary;
  EXPECT_LT(boundary, 9);
}
