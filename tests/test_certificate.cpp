// Certificates of the force-closure verdict through the C++ API: hand-derived
// cases, check_certificate rejecting broken ones, and agreement with the
// verdict on generated grasps of every kind (the Python verifier's round trip
// is tests/certificate).
#include <concur/certificate.hpp>
#include <concur/generate.hpp>
#include <concur/judge.hpp>
#include <gtest/gtest.h>

#include "support.hpp"

using concur::certificate_kind;
using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

concur::grasp bending(rational mu) {
  // Three-point bending (docs/forces.md): force closure for every mu > 0.
  return concur::grasp({planar(q(0), q(-1), q(0), q(1)), planar(q(2), q(1), q(0), q(-1)),
                        planar(q(-2), q(1), q(0), q(-1))},
                       mu);
}

TEST(Certificate, BendingHasBalancedForcesInsideTheCones) {
  const concur::grasp g = bending(q(1, 2));
  const auto c = concur::certify_force_closure(g);
  ASSERT_EQ(c.kind, certificate_kind::internal_forces);
  EXPECT_EQ(concur::check_certificate(g, c), "");
  // Independently: the sums vanish and each force has f.n > 0.
  for (int d = 0; d < 3; ++d) EXPECT_EQ(c.forces[0][d] + c.forces[1][d] + c.forces[2][d], 0);
  for (int i = 0; i < 3; ++i) {
    const auto& n = g[i].inward_normal;
    EXPECT_GT(c.forces[i][0] * n[0] + c.forces[i][1] * n[1] + c.forces[i][2] * n[2], 0);
  }
}

TEST(Certificate, BrokenCertificatesAreRejected) {
  const concur::grasp g = bending(q(1, 2));
  auto c = concur::certify_force_closure(g);
  auto broken = c;
  broken.forces[0][1] *= 2;  // no longer balanced
  EXPECT_EQ(concur::check_certificate(g, broken), "the forces do not sum to zero");
  broken = c;
  for (auto& f : broken.forces)
    for (auto& x : f) x = -x;  // balanced, but pointing out of the object
  EXPECT_EQ(concur::check_certificate(g, broken), "contact 0: the force is not strictly inside the cone");
  // mu = 0: cones without interior; the certificate is a rigid motion.
  const concur::grasp flat = bending(q(0));
  const auto m = concur::certify_force_closure(flat);
  ASSERT_EQ(m.kind, certificate_kind::rigid_motion);
  EXPECT_EQ(concur::check_certificate(flat, m), "");
  auto zero = m;
  zero.velocity = zero.angular_velocity = {q(0), q(0), q(0)};
  EXPECT_EQ(concur::check_certificate(flat, zero), "the rigid motion is zero at every contact");
  EXPECT_NE(concur::check_certificate(flat, concur::force_closure_certificate{}), "");
}

TEST(Certificate, MissingSectorIsARotationAboutTheOtherContacts) {
  // Contact 1 (0-based) tilted out of z = 0 beyond its cone: tan(delta) = 5 > mu.
  concur::grasp g({planar(q(1), q(0), q(-1), q(0)), {{q(-1), q(1), q(0)}, {q(1), q(-1), q(10)}},
                   planar(q(-1), q(-1), q(1), q(1))},
                  q(1, 10));
  const auto c = concur::certify_force_closure(g);
  ASSERT_EQ(c.kind, certificate_kind::rigid_motion);
  ASSERT_TRUE(c.missing_sector.has_value());
  EXPECT_EQ(*c.missing_sector, 1);
  // omega is along r_2 - r_0 = (-2, -1, 0), v = -omega x r_0.
  EXPECT_EQ(c.angular_velocity[2], 0);
  EXPECT_EQ(c.angular_velocity[0], 2 * c.angular_velocity[1]);
  EXPECT_EQ(concur::check_certificate(g, c), "");
}

TEST(Certificate, AgreesWithTheVerdictOnEveryGeneratedKind) {
  using concur::generate_kind;
  for (generate_kind kind : {generate_kind::random, generate_kind::degenerate, generate_kind::near,
                             generate_kind::tangent, generate_kind::fc_tie}) {
    concur::generator source(kind, 17);
    int closure = 0, not_closure = 0;
    for (int n = 0; n < 60; ++n) {
      const concur::grasp g = source.next();
      const concur::judge_result r = concur::judge(g);
      const auto c = concur::certify_force_closure(g, r);
      ASSERT_NE(c.kind, certificate_kind::none) << c.reason;
      EXPECT_EQ(c.kind == certificate_kind::internal_forces, r.forces.force_closure);
      EXPECT_EQ(concur::check_certificate(g, c), "");
      (r.forces.force_closure ? closure : not_closure)++;
    }
    if (kind == generate_kind::random || kind == generate_kind::near) EXPECT_GT(closure, 0);
    EXPECT_GT(not_closure, 0);
  }
}

}  // namespace
