// The criterion (Steps 1 and 4) on hand-derived exact cases and against CGAL.
#include <concur/criterion.hpp>
#include <concur/judge.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "support.hpp"

using concur::location;
using concur::pair_point;
using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

struct counts {
  int inside, boundary, outside;
};

void expect_counts(const concur::criterion_result& r, const std::array<counts, 3>& want) {
  ASSERT_EQ(r.permutations.size(), 3u);
  const int order[3][3] = {{1, 2, 3}, {2, 3, 1}, {3, 1, 2}};
  for (int m = 0; m < 3; ++m) {
    const auto& p = r.permutations[m];
    EXPECT_EQ(p.i, order[m][0]);
    EXPECT_EQ(p.j, order[m][1]);
    EXPECT_EQ(p.k, order[m][2]);
    EXPECT_EQ(p.inside, want[m].inside) << "permutation " << m;
    EXPECT_EQ(p.boundary, want[m].boundary) << "permutation " << m;
    EXPECT_EQ(p.outside, want[m].outside) << "permutation " << m;
    EXPECT_EQ(p.satisfied, want[m].inside >= 1 || want[m].boundary >= 3);
  }
}

}  // namespace

// In the plane z = 0 with mu = 1 every sector is the right angle n +/- perp(n),
// perp(n) = (-n_y, n_x): all directions are rational and every case below is
// worked out by hand in the comments.

TEST(criterion, overlapping_edge_rays_and_generic_crossings) {
  // S1 = {x >= 0, y >= 0} at (0,0); S2 = {x <= 4, y >= 0} at (4,0); S3 at (2,4)
  // opens downwards: rays (2+u, 4-u), (2-u, 4-u).
  // P_12: L1- (the x axis) and L2+ overlap along C1C2: {C1, C2}, both strictly
  //       inside S3 (|x - 2| < 4 - y).                          -> (2, 0, 0)
  // P_23: L2+ x L3- = (-2, 0), L2- x L3+ = (4, 2): vs S1 outside, inside -> (1, 0, 1)
  // P_31: L3+ x L1- = (6, 0), L3- x L1+ = (0, 2): vs S2 outside, inside -> (1, 0, 1)
  const concur::grasp g({planar(0, 0, 1, 1), planar(4, 0, -1, 1), planar(2, 4, 0, -1)}, q(1));
  const auto r = concur::evaluate_criterion(g);
  expect_counts(r, {{{2, 0, 0}, {1, 0, 1}, {1, 0, 1}}});
  EXPECT_TRUE(r.verdict);
  EXPECT_FALSE(r.failed_step.has_value());
  ASSERT_EQ(r.permutations[0].points.size(), 2u);
  EXPECT_EQ(r.permutations[0].points[0].kind, pair_point::origin::apex_i);
  EXPECT_EQ(r.permutations[0].points[1].kind, pair_point::origin::apex_j);
}

TEST(criterion, points_exactly_on_boundaries_and_crossings_at_an_apex) {
  // As above with C3 at (2,2): its rays along (-1,-1), (1,-1) pass exactly
  // through C1 and C2.
  // P_12 = {C1, C2} (the overlap along C1C2), on L3- and L3+: boundary 2.
  // P_23: L2+ x L3- crosses at (0,0) = C1 (t = 4, u = 2), C2 lies on L3+:
  //       {C2, C1}: C2 on L1-, C1 the apex of S1: boundary 2.  P_31 mirrors it.
  const concur::grasp g({planar(0, 0, 1, 1), planar(4, 0, -1, 1), planar(2, 2, 0, -1)}, q(1));
  const auto r = concur::evaluate_criterion(g);
  expect_counts(r, {{{0, 2, 0}, {0, 2, 0}, {0, 2, 0}}});
  EXPECT_FALSE(r.verdict);
  EXPECT_EQ(r.failed_step, 4);
  bool crossing_at_apex = false;
  for (const auto& p : r.permutations[1].points)
    crossing_at_apex |= p.kind == pair_point::origin::crossing && p.against_k == location::boundary;
  EXPECT_TRUE(crossing_at_apex);
}

TEST(criterion, three_boundary_points_satisfy_a_permutation) {
  // mu = 1/2 at C1 (0,0) with n = (2,1): rays along (1,0) and (3,4).  C2 (6,0)
  // mirrors it: rays (-1,0), (-3,4).  C3 = (3,4) with n = (0,-1) and its own
  // mu = 3/4: rays along (-3,-4) and (3,-4), i.e. through C1 and C2.
  // L1+ and L2- cross exactly at C3, and every P_ij = {C1, C2, C3}: each point
  // on the boundary of S_k (one of them its apex).  The polygon is the triangle.
  const concur::grasp g({planar(0, 0, 2, 1), planar(6, 0, -2, 1), planar(3, 4, 0, -1, q(3, 4))}, q(1, 2));
  const auto r = concur::evaluate_criterion(g);
  expect_counts(r, {{{0, 3, 0}, {0, 3, 0}, {0, 3, 0}}});
  EXPECT_TRUE(r.verdict);
}

TEST(criterion, exactly_parallel_irrational_rays_do_not_cross) {
  // C1 (0,0) and C2 (4,0) have the same normal (0, 1, 1/10), mu = 1/2: D is not a
  // square, the rays are irrational and L1+ || L2+, L1- || L2- exactly.  Only
  // L1- x L2+ crosses (at x = 2, on the axis of S3, whose normal is (0,1)).
  const concur::grasp g({concur::contact{{0, 0, 0}, {0, 1, q(1, 10)}, std::nullopt},
                         concur::contact{{4, 0, 0}, {0, 1, q(1, 10)}, std::nullopt}, planar(2, 3, 0, 1)},
                        q(1, 2));
  const auto j = concur::judge(g);
  ASSERT_EQ(j.criterion.permutations.size(), 3u);
  const auto& p12 = j.criterion.permutations[0];
  ASSERT_EQ(p12.points.size(), 1u);
  EXPECT_EQ(p12.points[0].kind, pair_point::origin::crossing);
  EXPECT_EQ(p12.points[0].side_i, 0);
  EXPECT_EQ(p12.points[0].side_j, 1);
  EXPECT_EQ(p12.inside, 1);
  EXPECT_GT(j.exact_fallbacks, 0);  // the parallelism could only be settled exactly
}

TEST(criterion, missing_sector_fails_step_1) {
  const concur::grasp g({concur::contact{{0, 0, 0}, {4, 0, 3}, std::nullopt}, planar(4, 0, -1, 1), planar(2, 4, 0, -1)},
                        q(3, 4));
  const auto r = concur::evaluate_criterion(g);
  EXPECT_FALSE(r.verdict);
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_TRUE(r.permutations.empty());
}

namespace {

using concur::contact;
using concur::grasp;
using concur::vector_3;

grasp transform(const grasp& g, const concur::test::matrix_3& rot, const vector_3& shift, const rational& scale,
                const std::array<rational, 3>& normal_scale) {
  std::array<contact, 3> cs = g.contacts();
  for (int i = 0; i < 3; ++i) {
    vector_3 p = concur::test::apply(rot, cs[i].position), n = concur::test::apply(rot, cs[i].inward_normal);
    for (int d = 0; d < 3; ++d) {
      cs[i].position[d] = p[d] * scale + shift[d];
      cs[i].inward_normal[d] = n[d] * normal_scale[i];
    }
  }
  return grasp(cs, g.friction_coefficient());
}

void expect_same(const concur::judge_result& a, const concur::judge_result& b, const std::array<int, 3>& relabel,
                 int trial) {
  ASSERT_EQ(a.criterion.verdict, b.criterion.verdict) << "trial " << trial;
  ASSERT_EQ(a.criterion.failed_step, b.criterion.failed_step) << "trial " << trial;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.sectors[relabel[i]].exists, b.sectors[i].exists) << "trial " << trial;
    EXPECT_EQ(a.sectors[relabel[i]].tangent, b.sectors[i].tangent) << "trial " << trial;
  }
  ASSERT_EQ(a.criterion.permutations.size(), b.criterion.permutations.size());
  for (std::size_t m = 0; m < b.criterion.permutations.size(); ++m) {
    const auto& pa = a.criterion.permutations[static_cast<std::size_t>(relabel[m])];
    const auto& pb = b.criterion.permutations[m];
    EXPECT_EQ(pa.inside, pb.inside) << "trial " << trial;
    EXPECT_EQ(pa.boundary, pb.boundary) << "trial " << trial;
    EXPECT_EQ(pa.outside, pb.outside) << "trial " << trial;
  }
}

}  // namespace

TEST(criterion_property, invariant_under_rational_motions_scalings_and_relabelling) {
  concur::test::random_grasps gen(42);
  const auto rot = concur::test::multiply(
      concur::test::pythagorean_rotation(2, 3, 4, 5),
      concur::test::multiply(concur::test::pythagorean_rotation(0, 5, 12, 13),
                             concur::test::pythagorean_rotation(1, 8, -15, 17)));
  int verdict_true = 0, verdict_false_4 = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const grasp g = gen.next();
    const concur::judge_result base = concur::judge(g);
    verdict_true += base.criterion.verdict;
    verdict_false_4 += base.criterion.failed_step == 4;
    const vector_3 shift = {gen.small(50), gen.small(50), gen.small(50)};
    const rational scale = q(1 + static_cast<long>(gen.rng()() % 1000), 1 + static_cast<long>(gen.rng()() % 97));
    const std::array<rational, 3> ns = {q(1, 3 + trial % 7), q(7 + trial % 11, 2), q(1000001, 1000)};
    expect_same(base, concur::judge(transform(g, rot, shift, scale, ns)), {0, 1, 2}, trial);
    // Cyclic relabelling (2, 3, 1): new contact m is old contact m + 1, and the
    // new permutation (1,2,3) is the old (2,3,1).
    const auto& c = g.contacts();
    const grasp relabelled({c[1], c[2], c[0]}, g.friction_coefficient());
    expect_same(base, concur::judge(relabelled), {1, 2, 0}, trial);
  }
  // The generator must exercise both outcomes for the test to mean anything.
  EXPECT_GT(verdict_true, 20);
  EXPECT_GT(verdict_false_4, 20);
}

TEST(criterion_property, invariant_under_huge_and_tiny_scalings) {
  // Scaling positions by 2^+-500 and each normal by 2^+-500 changes no sign;
  // the double intervals overflow or underflow there, so this exercises the
  // exact fallback and the power-of-two scaling of the filter.
  concur::test::random_grasps gen(500);
  const rational big = rational(mpz_class(1) << 500), tiny = 1 / big;
  int compared = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const grasp g = trial % 2 ? gen.next() : gen.planar_degenerate();
    const concur::judge_result base = concur::judge(g);
    const auto id = concur::test::multiply(concur::test::pythagorean_rotation(2, 1, 0, 1),
                                           concur::test::pythagorean_rotation(2, 1, 0, 1));
    for (const rational& s : {big, tiny}) {
      const auto j = concur::judge(transform(g, id, {0, 0, 0}, s, {s, 1 / s, s * s}));
      expect_same(base, j, {0, 1, 2}, trial);
      EXPECT_EQ(base.exists(), j.exists()) << trial;
      EXPECT_EQ(base.polygons.concurrent.kind, j.polygons.concurrent.kind) << trial;
      EXPECT_EQ(base.polygons.equilibrium.kind, j.polygons.equilibrium.kind) << trial;
      EXPECT_EQ(base.forces.force_closure, j.forces.force_closure) << trial;
      if (base.polygons.concurrent.area && j.polygons.concurrent.area) {
        const double expected = *base.polygons.concurrent.area * std::ldexp(1.0, s == big ? 1000 : -1000);
        if (std::isfinite(expected) && expected > 0)
          EXPECT_NEAR(*j.polygons.concurrent.area / expected, 1.0, 1e-9) << trial;
      }
    }
    ++compared;
  }
  EXPECT_EQ(compared, 150);
}
