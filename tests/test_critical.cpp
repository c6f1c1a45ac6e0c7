// The critical friction coefficient: the exact judge just below and just
// above mu* (force closure is monotone in mu, so any distance will do), closed
// forms derived by hand, metamorphic invariance, and the degenerate inputs
// where the concurrency polynomial vanishes identically or factors.
#include <concur/critical_friction.hpp>
#include <concur/forces.hpp>
#include <concur/generate.hpp>
#include <concur/io.hpp>
#include <concur/judge.hpp>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "support.hpp"

using concur::critical_friction;
using concur::critical_value;
using concur::friction_event;
using concur::friction_parameter;
using concur::grasp;
using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

/// g with the parameter lam: mu = lam, or every coefficient times lam.
grasp at(const grasp& g, friction_parameter parameter, const rational& lam) {
  std::array<concur::contact, 3> cs = g.contacts();
  if (parameter == friction_parameter::scale) {
    for (int i = 0; i < 3; ++i) cs[static_cast<std::size_t>(i)].friction_coefficient = lam * g.friction_coefficient(i);
    return grasp(cs, lam * g.friction_coefficient());
  }
  return grasp(cs, lam);
}

bool force_closure(const grasp& g) { return concur::decide_force_closure(g).force_closure; }
bool two_dimensional(const grasp& g) {
  return concur::judge(g, {false}).polygons.concurrent.kind == concur::polygon_kind::polygon;
}

rational pow2(int e) {
  rational r(1);
  if (e >= 0) mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  else mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  return r;
}

/// The property mu* stands for, checked by the exact judge: false at
/// rationals below it (1e-9 and 2^-100 relative), true above, false at mu*
/// itself when it is rational (the strict convention).
template <class Holds>
void expect_threshold(const grasp& g, friction_parameter parameter, const critical_value& v, Holds holds,
                      const std::string& what) {
  if (v.infinite) {
    // Never: not even with very much friction.
    EXPECT_FALSE(holds(at(g, parameter, rational(1000000)))) << what;
    return;
  }
  const auto [lo, hi] = v.mu_bounds(160);
  ASSERT_LE(lo, hi) << what;
  for (const rational eps : {rational(1, 1000000000), pow2(-100)}) {
    if (lo > 0) EXPECT_FALSE(holds(at(g, parameter, lo * (1 - eps)))) << what << " just below";
    const rational above = hi > 0 ? hi * (1 + eps) : eps;
    EXPECT_TRUE(holds(at(g, parameter, above))) << what << " just above";
  }
  if (v.mu) {
    EXPECT_FALSE(holds(at(g, parameter, *v.mu))) << what << " at mu* itself (strict)";
    EXPECT_EQ(v.approx, concur::nearest_double(*v.mu, "mu")) << what;
  }
  // The double is the nearest to the exact value: both bounds round to it.
  EXPECT_EQ(concur::nearest_double(lo, "lo"), v.approx) << what;
  EXPECT_EQ(concur::nearest_double(hi, "hi"), v.approx) << what;
}

void expect_both(const grasp& g, const std::string& what) {
  const critical_friction c = concur::critical_mu(g);
  expect_threshold(g, c.parameter, c.force_closure, force_closure, what + " mu*");
  expect_threshold(g, c.parameter, c.polygon, two_dimensional, what + " mu_T*");
  // (No order between mu* and mu_T*: forces may meet behind a contact,
  // erratum 4, so force closure does not need the polygon; the degenerate
  // corpus has grasps with mu* < mu_T*.)
}

TEST(CriticalMu, GeneratedCorporaSwitchExactlyAtMuStar) {
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::near, concur::generate_kind::tangent}) {
    concur::generator source(kind, 7);
    for (int n = 0; n < 25; ++n) expect_both(source.next(), "kind " + std::to_string(static_cast<int>(kind)) + " #" + std::to_string(n));
  }
}

TEST(CriticalMu, PaperConfigurations) {
  std::ifstream in(std::string(CONCUR_EXAMPLES_DIR) + "/data/paper_ellipsoid.jsonl");
  std::string line;
  int seen = 0;
  while (std::getline(in, line)) {
    const grasp g = concur::parse_grasp(line);
    expect_both(g, "paper line " + std::to_string(++seen));
  }
  EXPECT_EQ(seen, 3);
}

TEST(CriticalMu, PaperConfigurationAIsRational) {
  // docs/design.md section 4: configuration (a) has a rational mu* ~ 0.0082766
  // (planar with K along z: every radicand is mu^2 times a square, so the
  // concurrency condition is a cubic in mu with a rational root).
  std::ifstream in(std::string(CONCUR_EXAMPLES_DIR) + "/data/paper_ellipsoid.jsonl");
  std::string line;
  ASSERT_TRUE(static_cast<bool>(std::getline(in, line)));
  const critical_friction c = concur::critical_mu(concur::parse_grasp(line));
  ASSERT_TRUE(c.force_closure.mu.has_value());
  EXPECT_NEAR(c.force_closure.approx, 0.0082766, 1e-7);
  ASSERT_EQ(c.force_closure.events.size(), 1u);
  EXPECT_EQ(c.force_closure.events[0].kind, friction_event::concurrent);
}

// Contacts in z = 0 whose in-plane normals all point at the origin, inside
// the triangle (5,0), (-3,4), (-3,-4) (each |r_i| = 5): forces along the
// projected normals balance with positive magnitudes.  Tilting normal i out
// of the plane by tan(delta_i) = t_i makes sector i appear exactly at mu =
// t_i, and the grasp is force-closure as soon as all three exist:
// mu* = tan(max delta_i) = max t_i.
grasp tilted(const rational& t1, const rational& t2, const rational& t3, const rational& mu) {
  return grasp({concur::contact{{5, 0, 0}, {-5, 0, 5 * t1}, {}}, concur::contact{{-3, 4, 0}, {3, -4, 5 * t2}, {}},
                concur::contact{{-3, -4, 0}, {3, 4, 5 * t3}, {}}},
               mu);
}

TEST(CriticalMu, TiltedNormalsGiveTheTangentOfTheLargestTilt) {
  const critical_friction c = concur::critical_mu(tilted(q(1, 3), q(1, 2), q(1, 4), q(1)));
  ASSERT_TRUE(c.force_closure.mu.has_value());
  EXPECT_EQ(*c.force_closure.mu, q(1, 2));
  ASSERT_FALSE(c.force_closure.events.empty());
  EXPECT_EQ(c.force_closure.events[0].kind, friction_event::sector_appears);
  EXPECT_EQ(c.force_closure.events[0].contacts, std::vector<int>{2});
  EXPECT_EQ(*c.polygon.mu, q(1, 2));  // the polygon needs all three sectors too
  // Tangents 7/24, 1/5, 3/4: the largest wins.
  EXPECT_EQ(*concur::critical_mu(tilted(q(7, 24), q(1, 5), q(3, 4), q(2))).force_closure.mu, q(3, 4));
  // The convention: at mu* not force-closure, just above it is.
  EXPECT_FALSE(force_closure(tilted(q(1, 3), q(1, 2), q(1, 4), q(1, 2))));
  EXPECT_TRUE(force_closure(tilted(q(1, 3), q(1, 2), q(1, 4), q(1, 2) + q(1, 1000000))));
  // Margin mu / mu*: 1 / (1/2) = 2 exactly, as a double.
  EXPECT_EQ(concur::friction_margin(tilted(q(1, 3), q(1, 2), q(1, 4), q(1)), c), 2.0);
}

TEST(CriticalMu, TwoFingerPinchGivesCrossOverDot) {
  // Fingers 1, 2 at (0,0), (4,0) with normals (4,-1), (-4,-1); finger 3 at
  // (2,3) pushing down.  Below mu = 1/4 every admissible force points
  // strictly downwards (negative y), so none balance; at 1/4 the pinch along
  // e12 appears: mu* = |e12 x n1| / (e12 . n1) = 4 / 16.
  const grasp g({planar(0, 0, 4, -1), planar(4, 0, -4, -1), planar(2, 3, 0, -1)}, q(1));
  const critical_friction c = concur::critical_mu(g);
  ASSERT_TRUE(c.force_closure.mu.has_value());
  EXPECT_EQ(*c.force_closure.mu, q(1, 4));
  // Which boundaries, by hand: K = +z, so d+ is the normal turned
  // counter-clockwise.  n1 = (4,-1) turned counter-clockwise by atan(1/4)
  // runs along e12 (d1+); n2 = (-4,-1) turned clockwise along -e12 (d2-).
  int pinches = 0;
  for (const auto& e : c.force_closure.events) {
    if (e.kind != friction_event::pinch) continue;
    ++pinches;
    if (e.contacts == std::vector<int>{1, 2}) EXPECT_EQ(e.boundaries, "+");
    else if (e.contacts == std::vector<int>{2, 1}) EXPECT_EQ(e.boundaries, "-");
    else ADD_FAILURE() << "unexpected pinch " << e.contacts[0] << e.contacts[1];
  }
  EXPECT_EQ(pinches, 2);
  expect_both(g, "pinch");
}

TEST(CriticalMu, PlanarNormalsRotatedByARationalTangent) {
  // Normals pointing at the origin (inside the triangle), each rotated
  // counter-clockwise by theta with tan theta = 3/4 (cos 4/5, sin 3/5).  For
  // mu < tan theta every admissible force has a positive moment about the
  // origin, so none balance; above it the forces towards the origin are
  // strictly admissible: mu* = 3/4 for any such triangle.
  auto rotated = [](long x, long y) {  // the inward direction -(x, y) rotated by theta, times 5
    return std::pair<rational, rational>{q(-4 * x + 3 * y), q(-3 * x - 4 * y)};
  };
  const long pts[3][2] = {{5, 0}, {-3, 4}, {-3, -4}};
  std::array<concur::contact, 3> cs;
  for (int i = 0; i < 3; ++i) {
    const auto [nx, ny] = rotated(pts[i][0], pts[i][1]);
    cs[static_cast<std::size_t>(i)] = planar(q(pts[i][0]), q(pts[i][1]), nx, ny);
  }
  const grasp g(cs, q(1));
  const critical_friction c = concur::critical_mu(g);
  ASSERT_TRUE(c.force_closure.mu.has_value());
  EXPECT_EQ(*c.force_closure.mu, q(3, 4));
  expect_both(g, "rotated");
}

/// A rational rotation from the quaternion (a, b, c, d) (Euler-Rodrigues over
/// a^2 + b^2 + c^2 + d^2).
std::array<std::array<rational, 3>, 3> rotation(long a, long b, long c, long d) {
  const rational n = q(a * a + b * b + c * c + d * d);
  return {{{q(a * a + b * b - c * c - d * d) / n, q(2 * (b * c - a * d)) / n, q(2 * (b * d + a * c)) / n},
           {q(2 * (b * c + a * d)) / n, q(a * a - b * b + c * c - d * d) / n, q(2 * (c * d - a * b)) / n},
           {q(2 * (b * d - a * c)) / n, q(2 * (c * d + a * b)) / n, q(a * a - b * b - c * c + d * d) / n}}};
}

concur::vector_3 apply(const std::array<std::array<rational, 3>, 3>& m, const concur::vector_3& v) {
  concur::vector_3 out;
  for (int r = 0; r < 3; ++r) out[r] = m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2];
  return out;
}

/// Equal exact values: both rational and equal, or the same 40 digits (the
/// values are algebraic numbers of small height: distinct ones differ far
/// sooner).
void expect_same(const critical_value& a, const critical_value& b, const std::string& what) {
  ASSERT_EQ(a.infinite, b.infinite) << what;
  if (a.infinite) return;
  EXPECT_EQ(a.rational_value.has_value(), b.rational_value.has_value()) << what;
  if (a.rational_value && b.rational_value) EXPECT_EQ(*a.rational_value, *b.rational_value) << what;
  EXPECT_EQ(a.mu_decimal(40), b.mu_decimal(40)) << what;
  EXPECT_EQ(a.approx, b.approx) << what;
}

TEST(CriticalMu, InvariantUnderMotionScalingAndPermutation) {
  concur::test::random_grasps source(11);
  const auto R = rotation(1, 2, 3, 4);
  for (int n = 0; n < 12; ++n) {
    const grasp g = source.next();
    const critical_friction c = concur::critical_mu(g);
    std::array<concur::contact, 3> moved = g.contacts(), scaled = g.contacts(), permuted;
    const concur::vector_3 shift = {q(7, 3), q(-5), q(1, 9)};
    for (std::size_t i = 0; i < 3; ++i) {
      moved[i].position = apply(R, g.contacts()[i].position);
      for (int d = 0; d < 3; ++d) moved[i].position[d] += shift[d];
      moved[i].inward_normal = apply(R, g.contacts()[i].inward_normal);
      for (int d = 0; d < 3; ++d) {
        scaled[i].position[d] *= q(1000003, 7);
        scaled[i].inward_normal[d] *= q(3, 1 + static_cast<long>(i));  // each normal by its own factor
      }
    }
    permuted = {g.contacts()[2], g.contacts()[0], g.contacts()[1]};
    std::array<concur::contact, 3> swapped = {g.contacts()[1], g.contacts()[0], g.contacts()[2]};  // K flips
    const std::string what = "random #" + std::to_string(n);
    for (const auto& other : {moved, scaled, permuted, swapped}) {
      const critical_friction d = concur::critical_mu(grasp(other, g.friction_coefficient()));
      expect_same(c.force_closure, d.force_closure, what + " mu*");
      expect_same(c.polygon, d.polygon, what + " mu_T*");
    }
  }
}

TEST(CriticalMu, ScaleInvarianceAtHugeAndTinyMagnitudes) {
  const grasp g({planar(0, 0, 4, -1), planar(4, 0, -4, -1), planar(2, 3, 0, -1)}, q(1));
  for (const rational k : {pow2(300), pow2(-300)}) {
    std::array<concur::contact, 3> cs = g.contacts();
    for (auto& c : cs)
      for (int d = 0; d < 3; ++d) c.position[d] *= k;
    EXPECT_EQ(*concur::critical_mu(grasp(cs, q(1))).force_closure.mu, q(1, 4));
  }
}

TEST(CriticalMu, ParallelNormalsNeverForceClosure) {
  // All normals (0, 1) in the plane: every admissible force has a positive y
  // component, whatever mu, so the forces never balance.
  const grasp g({planar(0, 0, 0, 1), planar(4, 0, 0, 1), planar(1, 3, 0, 1)}, q(1));
  const critical_friction c = concur::critical_mu(g);
  EXPECT_TRUE(c.force_closure.infinite);
  EXPECT_EQ(c.force_closure.approx, HUGE_VAL);
  EXPECT_EQ(c.force_closure.mu_decimal(5), "inf");
  EXPECT_EQ(concur::friction_margin(g, c), 0.0);
  expect_both(g, "parallel");
}

TEST(CriticalMu, OpposedFingersNeedNoFriction) {
  // Fingers 1 and 2 face each other along x = 0, finger 3 pushes left at (3,
  // 2): for any mu > 0 lines through both of them and through (x, 2), 0 < x <
  // 2 mu, balance: mu* = 0 (and mu = 0 itself is not force-closure: no
  // sector exists without friction).
  const grasp g({planar(0, 0, 0, 1), planar(0, 4, 0, -1), planar(3, 2, -1, 0)}, q(1));
  const critical_friction c = concur::critical_mu(g);
  ASSERT_TRUE(c.force_closure.mu.has_value());
  EXPECT_EQ(*c.force_closure.mu, q(0));
  EXPECT_FALSE(force_closure(grasp(g.contacts(), q(0))));
  EXPECT_TRUE(force_closure(grasp(g.contacts(), q(1, 1000000000))));
  EXPECT_EQ(concur::friction_margin(g, c), HUGE_VAL);
}

TEST(CriticalMu, NormalAlongThePlaneNormalIsInfinite) {
  // Contact 3's normal is along K: the plane meets its cone in the apex only.
  const grasp g({planar(0, 0, 1, 1), planar(4, 0, -1, 1), concur::contact{{1, 3, 0}, {0, 0, 1}, {}}}, q(1));
  const critical_friction c = concur::critical_mu(g);
  EXPECT_TRUE(c.force_closure.infinite);
  EXPECT_TRUE(c.polygon.infinite);
}

TEST(CriticalMu, PerContactCoefficientsGiveACommonScale) {
  // The tilted grasp with mu_i = t_i * (2, 1, 4): sector i appears at scale
  // lambda = t_i / m_i, i.e. 1/6, 1/2, 1/16; lambda* = 1/2.
  std::array<concur::contact, 3> cs = tilted(q(1, 3), q(1, 2), q(1, 4), q(1)).contacts();
  cs[0].friction_coefficient = q(2);
  cs[1].friction_coefficient = q(1);
  cs[2].friction_coefficient = q(4);
  const grasp g(cs, q(1));
  const critical_friction c = concur::critical_mu(g);
  EXPECT_EQ(c.parameter, friction_parameter::scale);
  ASSERT_TRUE(c.force_closure.mu.has_value());
  EXPECT_EQ(*c.force_closure.mu, q(1, 2));
  EXPECT_EQ(concur::friction_margin(g, c), 2.0);  // as given, lambda = 1: twice the critical scale
  expect_both(g, "per-contact");
}

TEST(CriticalMu, RefinedDigitsAreCertified) {
  // mu* = 1/3 exactly: every digit is 3.
  const critical_friction c = concur::critical_mu(tilted(q(1, 3), q(1, 5), q(1, 7), q(1)));
  EXPECT_EQ(c.force_closure.mu_decimal(30), "3." + std::string(29, '3') + "e-1");
  // Paper (b): mu* = sqrt(u*) with u* rational, not a square: digits from
  // the bounds agree with the double.
  std::ifstream in(std::string(CONCUR_EXAMPLES_DIR) + "/data/paper_ellipsoid.jsonl");
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const critical_value v = concur::critical_mu(concur::parse_grasp(line)).force_closure;
  ASSERT_TRUE(v.rational_value.has_value());
  EXPECT_FALSE(v.mu.has_value());
  const std::string digits = v.mu_decimal(60);
  const auto [lo, hi] = v.mu_bounds(400);
  // The decimal, read back, lies within half a unit of its last place of mu*.
  const rational d = concur::parse_rational(digits, "decimal");
  const rational unit = concur::parse_rational("1e" + std::to_string(-1 - 59), "unit");
  EXPECT_LE(abs(d - lo), unit / 2 + (hi - lo));
  // u* = mu*^2 lies within the bounds squared.
  EXPECT_LE(lo * lo, *v.rational_value);
  EXPECT_GE(hi * hi, *v.rational_value);
}

TEST(CriticalMu, ProbabilityOfForceClosure) {
  const critical_friction c = concur::critical_mu(tilted(q(1, 3), q(1, 2), q(1, 4), q(1)));  // mu* = 1/2
  EXPECT_DOUBLE_EQ(concur::probability_normal(c.force_closure, 0.5, 0.1), 0.5);
  EXPECT_NEAR(concur::probability_normal(c.force_closure, 0.6, 0.1), 0.841344746, 1e-9);
  EXPECT_DOUBLE_EQ(concur::probability_uniform(c.force_closure, 0.0, 2.0), 0.75);
  EXPECT_EQ(concur::probability_uniform(c.force_closure, 0.6, 2.0), 1.0);
  // Samples: 0.5 itself is not above mu* (strict); 0.5000000000000001 is.
  EXPECT_DOUBLE_EQ(concur::probability_samples(c.force_closure, {0.1, 0.5, 0.5000000000000001, 3.0}), 0.5);
  EXPECT_THROW(concur::probability_normal(c.force_closure, 0.5, 0.0), std::invalid_argument);
}

TEST(CriticalMu, ProfileShowsTheCriterionsNonMonotonicity) {
  // Paper configuration (a) (erratum 5): the criterion goes TRUE -> FALSE ->
  // TRUE while the polygon stays 2-dimensional and force closure stays true.
  std::ifstream in(std::string(CONCUR_EXAMPLES_DIR) + "/data/paper_ellipsoid.jsonl");
  std::string line;
  std::getline(in, line);
  const grasp g = concur::parse_grasp(line);
  const concur::friction_profile p = concur::profile(g);
  ASSERT_EQ(p.pieces.size(), p.breakpoints.size());
  int flips = 0;
  for (std::size_t k = 1; k < p.pieces.size(); ++k) {
    const auto& a = p.pieces[k - 1].verdicts;
    const auto& b = p.pieces[k].verdicts;
    if (a.criterion && !b.criterion && a.force_closure && b.force_closure) ++flips;
  }
  EXPECT_GE(flips, 1);
  // Every piece's verdicts hold at its sample (judged again here) and the
  // first piece past mu* is force-closure.
  for (const auto& piece : p.pieces) {
    const concur::judge_result r = concur::judge(grasp(g.contacts(), piece.sample), {false});
    EXPECT_EQ(r.criterion.verdict, piece.verdicts.criterion);
    EXPECT_EQ(r.polygons.concurrent.kind, piece.verdicts.kind);
    EXPECT_EQ(r.forces.force_closure, piece.verdicts.force_closure);
  }
  // Force closure changes once, at mu*.
  const critical_value mu_star = concur::critical_mu(g).force_closure;
  int fc_changes = 0;
  for (std::size_t k = 1; k < p.pieces.size(); ++k)
    if (p.pieces[k].verdicts.force_closure != p.pieces[k - 1].verdicts.force_closure) {
      ++fc_changes;
      EXPECT_EQ(p.breakpoints[k].at.mu_decimal(30), mu_star.mu_decimal(30));
    }
  EXPECT_EQ(fc_changes, 1);
}

}  // namespace
