// The concurrent polygon: hand-built exact cases of every kind, the paper's
// configuration (a) against an independent long-double construction, CGAL's
// Boolean polygon against the exact vertex enumeration, and the criterion's
// soundness on random grasps.
#include <concur/generate.hpp>
#include <concur/io.hpp>
#include <concur/judge.hpp>
#include <concur/polygon.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>

#include "internals.hpp"
#include "support.hpp"

using concur::polygon_kind;
using concur::rational;
using concur::test::planar;
using concur::test::q;

namespace {

using pt = std::array<double, 3>;

/// Every expected point matches one vertex and vice versa.
void expect_vertices(const std::vector<pt>& got, const std::vector<std::array<double, 2>>& want, double tol = 1e-12) {
  ASSERT_EQ(got.size(), want.size());
  for (const auto& w : want) {
    bool found = false;
    for (const auto& g : got) found = found || (std::abs(g[0] - w[0]) <= tol && std::abs(g[1] - w[1]) <= tol);
    EXPECT_TRUE(found) << "missing vertex (" << w[0] << ", " << w[1] << ")";
  }
}

concur::polygon_analysis analyse(std::array<concur::contact, 3> cs, rational mu) {
  return concur::analyse_polygons(concur::grasp(cs, mu));
}

}  // namespace

// Plane z = 0, mu = 1: each sector is the right angle n +- perp(n),
// perp(n) = (-n_y, n_x).  C1 (0,0) n (1,1): S1 = {x >= 0, y >= 0}; C2 (0,-2)
// n (-1,1): S2 = {x <= 0, y >= -2}; S1 ∩ S2 is the ray {x = 0, y >= 0}.

TEST(polygon, single_point) {
  // C3 (1,0) n (-1,-1): S3 = {x <= 1, y <= 0} meets the ray only at (0,0).
  const auto a = analyse({planar(0, 0, 1, 1), planar(0, -2, -1, 1), planar(1, 0, -1, -1)}, q(1));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::point);
  EXPECT_TRUE(a.concurrent.bounded);
  EXPECT_FALSE(a.concurrent.area.has_value());
  expect_vertices(a.concurrent.vertices, {{0, 0}});
  EXPECT_TRUE(a.cross_check.agree);
}

TEST(polygon, bounded_segment) {
  // C3 (1,1) n (-1,-1): S3 = {x <= 1, y <= 1}: the segment (0,0)-(0,1).
  const auto a = analyse({planar(0, 0, 1, 1), planar(0, -2, -1, 1), planar(1, 1, -1, -1)}, q(1));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::segment);
  EXPECT_TRUE(a.concurrent.bounded);
  expect_vertices(a.concurrent.vertices, {{0, 0}, {0, 1}});
  // The triangle (0,0), (0,-2), (1,1) touches the segment only at C1.
  EXPECT_EQ(a.equilibrium.kind, polygon_kind::point);
}

TEST(polygon, ray) {
  // C3 (2,-2) n (-1,1): S3 = {x <= 2, y >= -2} keeps the whole ray.
  const auto a = analyse({planar(0, 0, 1, 1), planar(0, -2, -1, 1), planar(2, -2, -1, 1)}, q(1));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::segment);
  EXPECT_FALSE(a.concurrent.bounded);
  expect_vertices(a.concurrent.vertices, {{0, 0}});
}

TEST(polygon, unbounded_polygon) {
  // Normals (0,1) at (0,0), (4,0), (2,1): T = {y >= max(|x|, |x-4|, 1 + |x-2|)}
  // = {y >= max(4 - x, x)}, one vertex (2,2); it misses the triangle.
  const auto a = analyse({planar(0, 0, 0, 1), planar(4, 0, 0, 1), planar(2, 1, 0, 1)}, q(1));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::polygon);
  EXPECT_FALSE(a.concurrent.bounded);
  EXPECT_FALSE(a.concurrent.area.has_value());
  expect_vertices(a.concurrent.vertices, {{2, 2}});
  EXPECT_EQ(a.equilibrium.kind, polygon_kind::empty);
}

TEST(polygon, bounded_pentagon_with_exact_area) {
  // S1 = {x, y >= 0}, S2 = {x <= 4, y >= 0} at (4,0), S3 = {y <= 4 - |x - 2|} at
  // (2,4): the pentagon (0,0), (4,0), (4,2), (2,4), (0,2), area 16 - 2 - 2 = 12.
  // The contact triangle (0,0), (4,0), (2,4) lies inside it: area 8.
  const auto a = analyse({planar(0, 0, 1, 1), planar(4, 0, -1, 1), planar(2, 4, 0, -1)}, q(1));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::polygon);
  ASSERT_TRUE(a.concurrent.area.has_value());
  EXPECT_NEAR(*a.concurrent.area, 12.0, 1e-12);
  expect_vertices(a.concurrent.vertices, {{0, 0}, {4, 0}, {4, 2}, {2, 4}, {0, 2}});
  EXPECT_EQ(a.equilibrium.kind, polygon_kind::polygon);
  EXPECT_NEAR(*a.equilibrium.area, 8.0, 1e-12);
  // Counter-clockwise about K = +z.
  double twice = 0;
  const auto& v = a.concurrent.vertices;
  for (std::size_t t = 0; t < v.size(); ++t) twice += v[t][0] * v[(t + 1) % v.size()][1] - v[t][1] * v[(t + 1) % v.size()][0];
  EXPECT_GT(twice, 0);
}

TEST(polygon, area_in_a_tilted_plane) {
  // The 3-4-5 triangle grasp (T = the contact triangle, area 12) rotated by an
  // exact rotation and scaled by 1/2: area 3.
  const auto rot = concur::test::multiply(concur::test::pythagorean_rotation(0, 3, 4, 5),
                                          concur::test::pythagorean_rotation(2, 5, 12, 13));
  std::array<concur::contact, 3> cs = {planar(0, 0, 2, 1), planar(6, 0, -2, 1), planar(3, 4, 0, -1, q(3, 4))};
  for (auto& c : cs) {
    c.position = concur::test::apply(rot, c.position);
    for (auto& x : c.position) x /= 2;
    c.inward_normal = concur::test::apply(rot, c.inward_normal);
  }
  const auto a = analyse(cs, q(1, 2));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::polygon);
  EXPECT_NEAR(*a.concurrent.area, 3.0, 1e-12);
  EXPECT_EQ(a.concurrent.vertices.size(), 3u);
}

TEST(polygon, missing_sector_gives_an_empty_polygon) {
  const auto a = analyse({concur::contact{{0, 0, 0}, {4, 0, 3}, std::nullopt}, planar(4, 0, -1, 1), planar(2, 4, 0, -1)},
                         q(3, 4));
  EXPECT_EQ(a.concurrent.kind, polygon_kind::empty);
  EXPECT_EQ(a.equilibrium.kind, polygon_kind::empty);
  EXPECT_TRUE(a.cross_check.agree);
  EXPECT_NE(a.cross_check.reason.find("S1 tangent"), std::string::npos) << a.cross_check.reason;
}

TEST(polygon, paper_configuration_a_is_a_bounded_quadrilateral) {
  std::ifstream in(CONCUR_EXAMPLES_DIR "/data/paper_ellipsoid.jsonl");
  std::string line;
  std::getline(in, line);
  const concur::grasp g = concur::parse_grasp(line);
  const auto j = concur::judge(g);
  // Independent construction in long double: rotate each (in-plane) normal by
  // +-20 degrees and intersect the six half-planes by brute force.
  using L = long double;
  const L pi = 3.141592653589793238462643383279502884L, alpha = 20 * pi / 180;
  struct hp {
    L px, py, dx, dy;
  };
  std::vector<hp> h;
  for (int i = 0; i < 3; ++i) {
    const L px = g[i].position[0].get_d(), py = g[i].position[1].get_d();
    const L nx = g[i].inward_normal[0].get_d(), ny = g[i].inward_normal[1].get_d();
    const L c = std::cos(alpha), s = std::sin(alpha);
    h.push_back({px, py, c * nx + s * ny, -s * nx + c * ny});      // d- (clockwise): left side is inside
    h.push_back({px, py, -(c * nx - s * ny), -(s * nx + c * ny)});  // -d+
  }
  std::vector<std::array<double, 2>> want;
  for (std::size_t a = 0; a < h.size(); ++a)
    for (std::size_t b = a + 1; b < h.size(); ++b) {
      const L den = h[a].dx * h[b].dy - h[a].dy * h[b].dx;
      if (std::abs(den) < 1e-15L) continue;
      const L t = ((h[b].px - h[a].px) * h[b].dy - (h[b].py - h[a].py) * h[b].dx) / den;
      const L x = h[a].px + t * h[a].dx, y = h[a].py + t * h[a].dy;
      bool in = true;
      for (const auto& k : h) in = in && k.dx * (y - k.py) - k.dy * (x - k.px) >= -1e-15L;
      if (in) want.push_back({static_cast<double>(x), static_cast<double>(y)});
    }
  ASSERT_EQ(want.size(), 4u);
  EXPECT_EQ(j.polygons.concurrent.kind, polygon_kind::polygon);
  EXPECT_TRUE(j.polygons.concurrent.bounded);
  expect_vertices(j.polygons.concurrent.vertices, want, 1e-12);
  EXPECT_FALSE(j.polygons.cross_check.agree);  // erratum 2: the criterion says FALSE
  EXPECT_FALSE(j.criterion.verdict);
  EXPECT_TRUE(j.exists());
}

TEST(polygon_property, boolean_polygon_agrees_with_exact_vertex_enumeration) {
  concur::test::random_grasps gen(5);
  int polygons = 0, lower = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const concur::grasp g = trial % 2 ? gen.next() : gen.planar_degenerate();
    const concur::detail::prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const auto r = concur::detail::intersect(p, concur::detail::sector_lines(), true);
    const auto a = concur::detail::polygons_of(p, concur::detail::criterion_of(p), regions_of(p), true);
    if (r.kind == polygon_kind::polygon) {
      ++polygons;
      // CGAL's vertices (clipping artefacts removed) are the exact vertices.
      std::vector<std::array<double, 2>> want;
      for (const auto& v : r.vertices) {
        const auto q3 = p.embedding().approx_3d(v.approx[0], v.approx[1], static_cast<int>(p.apex_exponent()));
        want.push_back({q3[0], q3[1]});
      }
      ASSERT_EQ(a.concurrent.vertices.size(), r.vertices.size()) << "trial " << trial;
      for (std::size_t t = 0; t < want.size(); ++t) {
        bool found = false;
        for (const auto& gv : a.concurrent.vertices)
          found = found || (std::abs(gv[0] - want[t][0]) <= 1e-9 * (1 + std::abs(want[t][0])) &&
                            std::abs(gv[1] - want[t][1]) <= 1e-9 * (1 + std::abs(want[t][1])));
        EXPECT_TRUE(found) << "trial " << trial;
      }
      EXPECT_EQ(a.concurrent.area.has_value(), r.bounded);
    } else {
      ++lower;
      // Regularised Booleans lose lower-dimensional results: CGAL finds nothing.
      EXPECT_FALSE(concur::detail::cgal_intersection(p, {1024, 1024, 1024}, false).nonempty) << "trial " << trial;
      EXPECT_FALSE(concur::detail::cgal_intersection(p, {1024, 1024, 1024}, true).nonempty) << "trial " << trial;
    }
  }
  EXPECT_GT(polygons, 50);
  EXPECT_GT(lower, 50);
}

namespace {
/// A crossing of two lines in any frame (point_against_line's Point).
struct crossing_at {
  concur::detail::vertex v;
  template <class F>
  concur::detail::homogeneous_point<F> of(const concur::detail::frame<F>& f) const {
    return concur::detail::point_of(f, v);
  }
};
}  // namespace

TEST(polygon_property, lines_through_one_point_give_the_vertices_of_every_pair) {
  // intersect() judges a crossing once when a third line passes through it
  // (the pairs through it are skipped): its vertices are those of the plain
  // enumeration over every pair of lines in exact arithmetic, nothing skipped
  // and no cascade.
  using namespace concur::detail;
  int concurrent = 0, vertices = 0;
  for (const concur::grasp& g : concur::generate(concur::generate_kind::degenerate, 150, 17)) {
    const prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const frame<element>& f = p.exact_frame();
    const region t = intersect(p, sector_lines(), true);
    for (const std::vector<hp_line>* lines : {&sector_lines(), &sector_and_edge_lines()}) {
      for (const region* inner : {static_cast<const region*>(nullptr), &t}) {
        if (inner && lines == &sector_lines()) continue;
        const region r = intersect(p, *lines, lines == &sector_lines(), inner);
        // Every pair's crossing that lies in every half-plane, once each,
        // with the number of pairs through it.
        std::vector<std::pair<crossing_at, int>> want;
        for (std::size_t ia = 0; ia < lines->size(); ++ia)
          for (std::size_t ib = ia + 1; ib < lines->size(); ++ib) {
            const hp_line &a = (*lines)[ia], &b = (*lines)[ib];
            const int sw = sign(lines_orientation{a, b}(f));
            if (sw == 0) continue;
            const crossing_at c{vertex{a, b, shared_apex(a, b), {0, 0}}};
            const int sign_w = c.v.apex >= 0 ? 1 : sw;
            bool feasible = true;
            for (const hp_line& h : *lines) feasible = feasible && sign_w * sign(point_against_line<crossing_at>{h, &c}(f)) >= 0;
            if (!feasible) continue;
            bool seen = false;
            for (auto& w : want)
              if (sign(points_differ<crossing_at>{false, &c, &w.first}(f)) == 0 &&
                  sign(points_differ<crossing_at>{true, &c, &w.first}(f)) == 0) {
                ++w.second;
                seen = true;
              }
            if (!seen) want.push_back({c, 1});
          }
        ASSERT_EQ(r.vertices.size(), want.size());
        for (const auto& w : want) {
          concurrent += w.second > 1;
          bool found = false;
          for (const vertex& v : r.vertices) {
            const crossing_at got{v};
            found = found || (sign(points_differ<crossing_at>{false, &got, &w.first}(f)) == 0 &&
                              sign(points_differ<crossing_at>{true, &got, &w.first}(f)) == 0);
          }
          EXPECT_TRUE(found);
          ++vertices;
        }
      }
    }
  }
  EXPECT_GT(vertices, 300);
  EXPECT_GT(concurrent, 100);  // vertices where three or more lines meet
}

TEST(polygon_property, cgal_predicates_classify_the_criterion_points_alike) {
  concur::test::random_grasps gen(11);
  int compared = 0, with_boundary = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const concur::grasp g = trial % 2 ? gen.next() : gen.planar_degenerate();
    const concur::detail::prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const auto fast = concur::detail::criterion_of(p);
    const auto cg = concur::detail::cgal_criterion_counts(p);
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(fast.permutations[m].inside, cg[m][0]) << "trial " << trial;
      EXPECT_EQ(fast.permutations[m].boundary, cg[m][1]) << "trial " << trial;
      EXPECT_EQ(fast.permutations[m].outside, cg[m][2]) << "trial " << trial;
      with_boundary += cg[m][1] > 0;
    }
    ++compared;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(with_boundary, 20);  // the degenerate generator must hit boundaries
}

TEST(polygon_property, criterion_true_implies_a_polygon_and_equilibrium_implies_force_closure) {
  concur::test::random_grasps gen(77);
  int verdicts = 0, equilibria = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const concur::grasp g = trial % 2 ? gen.next() : gen.planar_degenerate();
    const auto j = concur::judge(g);
    if (j.criterion.verdict) {
      ++verdicts;
      EXPECT_EQ(j.polygons.concurrent.kind, polygon_kind::polygon) << "trial " << trial;
    }
    // A 2-dimensional equilibrium polygon holds an interior concurrency point
    // inside the triangle and strictly inside every sector: force closure.
    if (j.polygons.equilibrium.kind == polygon_kind::polygon) {
      ++equilibria;
      EXPECT_TRUE(j.forces.force_closure) << "trial " << trial;
    }
    EXPECT_EQ(j.polygons.cross_check.agree, j.criterion.verdict == j.exists());
  }
  EXPECT_GT(verdicts, 100);
  EXPECT_GT(equilibria, 100);
}

TEST(polygon_property, equilibrium_from_the_vertices_of_t_is_the_full_enumeration) {
  // T ∩ triangle computed from T's vertices plus the crossings with the edges
  // (the judge's way) equals the enumeration of all 36 crossings of the nine
  // lines: the same kind and the same exact vertices.
  concur::test::random_grasps gen(23);
  int compared = 0, nonempty = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const concur::grasp g = trial % 2 ? gen.next() : gen.planar_degenerate();
    const concur::detail::prepared p(g);
    if (!p.all_sectors_exist()) continue;
    const auto t = concur::detail::intersect(p, concur::detail::sector_lines(), true);
    if (t.kind == polygon_kind::empty) continue;
    const auto full = concur::detail::intersect(p, concur::detail::sector_and_edge_lines(), false);
    const auto fast = concur::detail::intersect(p, concur::detail::sector_and_edge_lines(), false, &t);
    ++compared;
    ASSERT_EQ(fast.kind, full.kind) << "trial " << trial;
    ASSERT_EQ(fast.vertices.size(), full.vertices.size()) << "trial " << trial;
    nonempty += full.kind != polygon_kind::empty;
    for (const auto& v : full.vertices) {
      bool found = false;
      for (const auto& w : fast.vertices)
        found = found || p.sign([&](const auto& f) {
                  const auto a = concur::detail::point_of(f, v), b = concur::detail::point_of(f, w);
                  return a.x * b.w - b.x * a.w;
                }).value == 0 && p.sign([&](const auto& f) {
                  const auto a = concur::detail::point_of(f, v), b = concur::detail::point_of(f, w);
                  return a.y * b.w - b.y * a.w;
                }).value == 0;
      EXPECT_TRUE(found) << "trial " << trial;
    }
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(nonempty, 200);
}

// Reliability issue, item 1: the grasp on which CGAL CORE's double filter met
// a divisor of 0.0 (magnitudes 1e100..1e303 in one grasp) and CORE wrote
// ./Core_Diagnostics, or exit(1)ed where it could not.  Its numbers span more
// than 2^600, so the polygon now comes from the exact vertices
// (cgal_frame_fits); CORE's report itself is tested in test_cgal_core.cpp.
TEST(polygon, the_grasp_that_made_cgal_core_write_is_judged_as_the_exact_layer_judges_it) {
  const concur::grasp g = concur::parse_grasp(
      R"({"id":"cw","mu":1,"contacts":[{"position":[0,0,0],"normal":[0,1,1e303]},)"
      R"({"position":[0,0,1e300],"normal":[0,1,0]},{"position":[0,-1,0],"normal":[1,1,1e100]}]})");
  EXPECT_FALSE(concur::detail::cgal_frame_fits(concur::detail::prepared(g)));
  const concur::judge_result boolean = concur::judge(g);
  concur::judge_settings fast;
  fast.boolean_polygon = false;
  const concur::judge_result exact = concur::judge(g, fast);
  EXPECT_EQ(boolean.polygons.concurrent.kind, polygon_kind::polygon);
  EXPECT_EQ(boolean.polygons.concurrent.kind, exact.polygons.concurrent.kind);
  EXPECT_EQ(boolean.polygons.concurrent.bounded, exact.polygons.concurrent.bounded);
  ASSERT_EQ(boolean.polygons.concurrent.vertices.size(), exact.polygons.concurrent.vertices.size());
  for (const pt& v : boolean.polygons.concurrent.vertices) {
    bool found = false;
    for (const pt& w : exact.polygons.concurrent.vertices) {
      bool near = true;  // both are approximations of one exact vertex
      for (int c = 0; c < 3; ++c) near = near && std::abs(v[c] - w[c]) <= 1e-12 * std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
      found = found || near;
    }
    EXPECT_TRUE(found) << "a Boolean vertex is not an exact one";
  }
  EXPECT_EQ(boolean.forces.force_closure, exact.forces.force_closure);
  EXPECT_EQ(boolean.criterion.verdict, exact.criterion.verdict);
}

// Found by fuzz_shapes: two contacts 1e-360 apart beside one at distance 1.
// The CGAL cones' numbers span more than 2^600, the lazy kernel's double
// approximations underflow, and CGAL 5.5's sweep reached an unreachable
// branch in boost::variant (UBSan; the sanitizer build of this test aborted).
// Now the polygon is taken from the exact vertices: the same as --fast.
TEST(polygon, numbers_beyond_the_lazy_kernels_range_take_the_exact_vertices) {
  const concur::grasp g = concur::parse_grasp(R"json({"id":[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1e2410]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]],"mu":0.5,"contacts" :[{"position":[1.2e-360,0.2e-360,0],"normal":[-0.9396926,-0.3420201,0]},{"position":[-0.8,1.3,0],"normal":[0.5,-0.8660254,0]},{"position":[-0.1e-360,-1.5e-400,0],"normal":[0.3,0.95,0]}]})json");
  const concur::detail::prepared pr(g);
  EXPECT_FALSE(concur::detail::cgal_frame_fits(pr));
  const concur::judge_result boolean = concur::judge(g);
  concur::judge_settings fast;
  fast.boolean_polygon = false;
  const concur::judge_result exact = concur::judge(g, fast);
  EXPECT_EQ(boolean.polygons.concurrent.kind, exact.polygons.concurrent.kind);
  EXPECT_EQ(boolean.polygons.concurrent.vertices.size(), exact.polygons.concurrent.vertices.size());
  EXPECT_EQ(boolean.forces.force_closure, exact.forces.force_closure);
  // A grasp of ordinary magnitudes still goes through CGAL.
  const concur::grasp ordinary = concur::parse_grasp(
      R"({"id":1,"mu":1,"contacts":[{"position":[0,0,0],"normal":[1,1,0]},{"position":[4,0,0],"normal":[-1,1,0]},)"
      R"({"position":[2,4,0],"normal":[0,-1,0]}]})");
  EXPECT_TRUE(concur::detail::cgal_frame_fits(concur::detail::prepared(ordinary)));
}

// Unbounded polygons list their finite vertices from the start of the
// boundary chain (counter-clockwise: the last and the first are not joined
// by an edge), in the default and the fast path alike (docs/cli.md).
namespace {

void expect_chain(const concur::grasp& g, const std::vector<std::array<double, 2>>& want) {
  for (const bool boolean : {true, false}) {
    const concur::judge_result j = concur::judge(g, concur::judge_settings{boolean});
    ASSERT_EQ(j.polygons.concurrent.vertices.size(), want.size()) << boolean;
    EXPECT_FALSE(j.polygons.concurrent.bounded);
    for (std::size_t t = 0; t < want.size(); ++t) {
      EXPECT_NEAR(j.polygons.concurrent.vertices[t][0], want[t][0], 1e-12) << "vertex " << t << " boolean " << boolean;
      EXPECT_NEAR(j.polygons.concurrent.vertices[t][1], want[t][1], 1e-12) << "vertex " << t << " boolean " << boolean;
    }
  }
}

}  // namespace

TEST(polygon, unbounded_vertices_start_the_chain) {
  // A 2-D recession cone: normals (0,1) at (0,0) and (6,0) with mu = 1
  // (y >= |x|, y >= |x - 6|) and at (3,4) with mu = 4 (y >= 4 + |x - 3|/4).
  // T = {y >= max(6 - x, 4 + |x - 3|/4, x)}: the chain comes down 6 - x to
  // (5/3, 13/3), runs by (3, 4) to (13/3, 13/3) and leaves up y = x.
  expect_chain(concur::grasp({planar(0, 0, 0, 1), planar(6, 0, 0, 1), planar(3, 4, 0, 1, q(4))}, q(1)),
               {{5.0 / 3, 13.0 / 3}, {3, 4}, {13.0 / 3, 13.0 / 3}});
  // A half-strip: S1 = {x >= 0, y >= 0}, S2 = {x <= 2, y >= 0} (normals
  // (1,1), (-1,1) at (0,0), (2,0), mu = 1), cut by y >= 1 + 2|x - 1| (normal
  // (0,1) at (1,1), mu = 1/2): down x = 0 to (0,3), by (1,1) to (2,3), up x = 2.
  expect_chain(concur::grasp({planar(0, 0, 1, 1), planar(2, 0, -1, 1), planar(1, 1, 0, 1, q(1, 2))}, q(1)),
               {{0, 3}, {1, 1}, {2, 3}});
  // The strip itself (a third sector, at (1,-5), that does not cut it; the
  // contacts ordered so that K = +z): two vertices, (0,0) before (2,0)
  // whichever way they were found.  With K = -z the chain runs the other way.
  expect_chain(concur::grasp({planar(2, 0, -1, 1), planar(0, 0, 1, 1), planar(1, -5, 0, 1)}, q(1)), {{0, 0}, {2, 0}});
  expect_chain(concur::grasp({planar(0, 0, 1, 1), planar(2, 0, -1, 1), planar(1, -5, 0, 1)}, q(1)), {{2, 0}, {0, 0}});
  // A ray: its one vertex.
  expect_chain(concur::grasp({planar(0, 0, 1, 1), planar(0, -2, -1, 1), planar(2, -2, -1, 1)}, q(1)), {{0, 0}});
}

TEST(polygon, unbounded_chains_agree_between_default_and_fast) {
  // Planar grasps whose normals all lean one way (so that T is often
  // unbounded), small integers (so that vertices often coincide): every
  // unbounded polygon lists the same vertices in the same order on both paths.
  std::mt19937 rng(11);
  auto pick = [&](int lo, int hi) { return static_cast<long>(std::uniform_int_distribution<int>(lo, hi)(rng)); };
  int unbounded = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::array<concur::contact, 3> cs;
    for (auto& c : cs) c = planar(q(pick(-5, 5)), q(pick(-5, 5)), q(pick(-3, 3)), q(pick(1, 3)), q(pick(1, 6), 2));
    std::optional<concur::grasp> made;
    try {
      made.emplace(cs, q(1));
    } catch (const std::invalid_argument&) {
      continue;  // collinear contacts
    }
    {
      const concur::grasp& g = *made;
      const auto a = concur::judge(g, concur::judge_settings{true}).polygons.concurrent;
      const auto b = concur::judge(g, concur::judge_settings{false}).polygons.concurrent;
      if (a.bounded || a.kind != polygon_kind::polygon) continue;
      ++unbounded;
      ASSERT_EQ(a.vertices.size(), b.vertices.size());
      for (std::size_t t = 0; t < a.vertices.size(); ++t) {
        // the same vertex at the same place (nearest of b's is b's t-th)
        std::size_t best = 0;
        double dist = HUGE_VAL;
        for (std::size_t s = 0; s < b.vertices.size(); ++s) {
          double d2 = 0;
          for (int c = 0; c < 3; ++c) d2 += (a.vertices[t][c] - b.vertices[s][c]) * (a.vertices[t][c] - b.vertices[s][c]);
          if (d2 < dist) {
            dist = d2;
            best = s;
          }
        }
        EXPECT_EQ(best, t) << "vertex " << t << " of " << a.vertices.size();
      }
    }
  }
  EXPECT_GE(unbounded, 20);
}

TEST(polygon, default_and_fast_print_the_same_numbers) {
  // The default path takes CGAL's boundary only for its order and prints the
  // exact vertices' approximations, as --fast does, from the same first
  // vertex: whole output lines are byte for byte the same.  Near corpora
  // keep a few differences: vertices 1e-14 apart whose approximate angles
  // about the centroid cannot order them (--fast), listed in another order.
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::tangent, concur::generate_kind::fc_tie, concur::generate_kind::near}) {
    int same = 0, total = 0;
    for (const concur::grasp& g : concur::generate(kind, 200, 5)) {
      const std::string a = concur::judgment_json(concur::judge(g, concur::judge_settings{true}));
      const std::string b = concur::judgment_json(concur::judge(g, concur::judge_settings{false}));
      ++total;
      same += a == b;
    }
    if (kind == concur::generate_kind::near) EXPECT_GE(same, total * 9 / 10);
    else EXPECT_EQ(same, total) << static_cast<int>(kind);
  }
}

TEST(polygon, generic_unbounded_polygon_is_no_tie) {
  // Cones of half-angle 45 degrees about (0,1), (1,10) and (-1,10): their
  // intersection is the 2-D cone between the directions (-9,11)/|.| and
  // (9,11)/|.| (the normals turned by -+45 degrees), no two boundaries
  // parallel, so the unbounded polygon rests on no tie.  (The recession cone's
  // first direction used to be compared with itself: an exact zero that made
  // every unbounded polygon an exact tie.)
  const concur::grasp g = concur::parse_grasp(
      R"({"id":1,"mu":1,"contacts":[{"position":[0,0,0],"normal":[0,1,0]},{"position":[4,0,0],"normal":[1,10,0]},)"
      R"({"position":[2,1,0],"normal":[-1,10,0]}]})");
  for (const bool boolean : {true, false}) {
    const concur::judge_result j = concur::judge(g, concur::judge_settings{boolean});
    EXPECT_EQ(j.polygons.concurrent.kind, concur::polygon_kind::polygon) << boolean;
    EXPECT_FALSE(j.polygons.concurrent.bounded) << boolean;
    EXPECT_EQ(j.ties.polygon, concur::tie_level::none) << boolean;
    EXPECT_EQ(j.stages.exact, 0) << boolean;
  }
}

// Scale invariance of the printed vertices and meeting point (issue #18):
// positions x 2^+-300 and x 10^+-200 give the same polygons, their vertices
// listed from the same vertex (the exact lowest: the scale moves no exact
// comparison), each the scaled vertex to within the stated accuracy
// (docs/cli.md: both faithful roundings of the exact coordinate, so at
// 2^+-300 at most one double apart; at 10^+-200, where the scale itself is
// rounded to a double, within 4), and the witness's meeting point likewise,
// in both modes.  The scaled grasps take the integer setup, the generated
// doubles the lazy one.
TEST(polygon, printed_vertices_scale_with_the_positions) {
  mpz_class two300, ten200;
  mpz_ui_pow_ui(two300.get_mpz_t(), 2, 300);
  mpz_ui_pow_ui(ten200.get_mpz_t(), 10, 200);
  int polygons = 0, points = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::near, concur::generate_kind::tangent})
    for (const concur::grasp& base : concur::generate(kind, 60, 14))
      for (const bool fast : {false, true}) {
        const auto j0 = concur::judge(base, concur::judge_settings{!fast});
        for (const rational& s : std::vector<rational>{rational(two300), rational(1) / rational(two300),
                                                       rational(ten200), rational(1) / rational(ten200)}) {
          const concur::grasp g = concur::test::scaled(base, s);
          const auto j = concur::judge(g, concur::judge_settings{!fast});
          const double f = s.get_d();
          const int ulps = mpz_popcount(s.get_num_mpz_t()) == 1 && mpz_popcount(s.get_den_mpz_t()) == 1 ? 1 : 4;
          for (const bool equilibrium : {false, true}) {
            const concur::polygon_result& a = equilibrium ? j0.polygons.equilibrium : j0.polygons.concurrent;
            const concur::polygon_result& b = equilibrium ? j.polygons.equilibrium : j.polygons.concurrent;
            ASSERT_EQ(a.kind, b.kind);
            ASSERT_EQ(a.bounded, b.bounded);
            ASSERT_EQ(a.vertices.size(), b.vertices.size());
            for (std::size_t k = 0; k < a.vertices.size(); ++k)
              for (int d = 0; d < 3; ++d)
                EXPECT_TRUE(concur::test::within_ulps(b.vertices[k][d], a.vertices[k][d] * f, ulps))
                    << static_cast<int>(kind) << " vertex " << k << " scale " << f << ": " << b.vertices[k][d]
                    << " against " << a.vertices[k][d] * f;
            polygons += a.kind == polygon_kind::polygon && a.bounded;
          }
          const auto &w0 = j0.forces.witness, &w = j.forces.witness;
          ASSERT_EQ(w0.has_value(), w.has_value());
          // The witness is the same at every scale (its rows on a fixed
          // grid, docs/cli.md), so its exact meeting point scales with the
          // positions, and both printed points are faithful roundings of
          // theirs.  (Before the grid, an ill-conditioned crossing moved by
          // up to 0.4% on near grasps at x 10^200.)
          if (w0 && w && w0->forces_inside && w->forces_inside && w0->point && w->point) {
            for (int d = 0; d < 3; ++d)
              EXPECT_TRUE(concur::test::within_ulps((*w->point)[d], (*w0->point)[d] * f, ulps))
                  << static_cast<int>(kind) << " scale " << f << ": " << (*w->point)[d] << " against "
                  << (*w0->point)[d] * f;
            ++points;
          }
        }
      }
  EXPECT_GT(polygons, 400);
  EXPECT_GT(points, 100);
}

// The printed numbers do not depend on the caller's rounding mode: the
// interval stage rounds upward, the double-word stage to nearest, each
// setting its own mode, MPFR rounds as asked (docs/math.md 8), and judge()
// runs the rest (angles, the witness's normalisation) to nearest.  Areas,
// vertices, angles, forces and meeting points are the same doubles
// whatever mode judge() is called in.
TEST(polygon, printed_numbers_are_the_same_in_every_rounding_mode) {
  int polygons = 0, points = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::near})
    for (const concur::grasp& g : concur::generate(kind, 60, 31))
      for (const bool fast : {false, true}) {
        const auto ref = concur::judge(g, concur::judge_settings{!fast});
        for (const int mode : {FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
          std::fesetround(mode);
          const auto j = concur::judge(g, concur::judge_settings{!fast});
          std::fesetround(FE_TONEAREST);
          for (const bool equilibrium : {false, true}) {
            const concur::polygon_result& a = equilibrium ? ref.polygons.equilibrium : ref.polygons.concurrent;
            const concur::polygon_result& b = equilibrium ? j.polygons.equilibrium : j.polygons.concurrent;
            ASSERT_EQ(a.kind, b.kind);
            EXPECT_EQ(a.area, b.area) << static_cast<int>(kind) << " mode " << mode;
            EXPECT_EQ(a.vertices, b.vertices) << static_cast<int>(kind) << " mode " << mode;
            polygons += a.kind == polygon_kind::polygon && a.bounded;
          }
          for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(ref.sectors[i].delta_deg, j.sectors[i].delta_deg) << "mode " << mode;
            EXPECT_EQ(ref.sectors[i].half_angle_deg, j.sectors[i].half_angle_deg) << "mode " << mode;
          }
          const auto &w0 = ref.forces.witness, &w = j.forces.witness;
          ASSERT_EQ(w0.has_value(), w.has_value());
          if (w0 && w) {
            EXPECT_EQ(w0->forces, w->forces) << static_cast<int>(kind) << " mode " << mode;
            EXPECT_EQ(w0->point, w->point) << static_cast<int>(kind) << " mode " << mode;
            points += w0->point.has_value();
          }
        }
      }
  EXPECT_GT(polygons, 300);
  EXPECT_GT(points, 100);
}

TEST(polygon_property, the_sweeps_meeting_points_are_enclosed_and_tight) {
  // The Boolean polygon's kernel gives the meeting point of two clipping-
  // triangle edges an interval from the clipping vertices' double-word balls
  // (src/sweep_kernel.hpp, kernel::Intersect_2), narrowing CGAL's own.  Every
  // such interval must hold the exact meeting point (CORE's exact
  // comparisons), in every rounding mode, and be at most 4 ulps wide where
  // CGAL's are often wider (near ties are ill-conditioned), wherever CGAL's
  // is wider than 2^-40 of its magnitude (a narrower one is kept, its ball
  // computed only when a predicate asks).  The kernel's
  // Compare_xy_2 and Orientation_2, which try those balls when the intervals
  // cannot decide, must give CORE's exact answers.
  const int modes[] = {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO};
  int pairs = 0, tight = 0, cgal_tight = 0, narrower = 0, wide = 0;
  int grasps = 0, compared = 0, by_balls = 0;
  for (const auto kind : {concur::generate_kind::near, concur::generate_kind::degenerate, concur::generate_kind::random}) {
    int m = 0, n = 0;
    for (const concur::grasp& g : concur::generate(kind, 60, 29)) {
      const std::string id = std::to_string(static_cast<int>(kind)) + "/" + std::to_string(n++);
      const concur::detail::prepared p(g);
      if (!p.all_sectors_exist() || !concur::detail::cgal_frame_fits(p)) continue;
      ++grasps;
      const int mode = modes[m++ % 4];
      const auto c = concur::detail::check_meeting_points(p, {1024, 2048, 1024}, mode);
      EXPECT_EQ(c.enclosing, c.pairs) << id << " mode " << mode;
      EXPECT_EQ(c.cgal_enclosing, c.pairs) << id;
      EXPECT_EQ(c.wider, 0) << id;
      EXPECT_EQ(c.compared_right, c.compared) << id << " mode " << mode;
      EXPECT_EQ(c.oriented_right, c.oriented) << id << " mode " << mode;
      compared += c.compared;
      by_balls += c.compared_by_balls + c.oriented_by_balls;
      pairs += c.pairs;
      tight += c.wide_tight;
      wide += c.wide;
      cgal_tight += c.cgal_tight;
      narrower += c.narrower;
    }
  }
  EXPECT_GT(grasps, 150);
  EXPECT_GT(pairs, 150 * 20);
  EXPECT_GT(wide, pairs / 5);
  EXPECT_GE(tight, wide * 90 / 100) << "tight " << tight << " of " << wide;
  EXPECT_LT(cgal_tight, tight) << "CGAL's own intervals: " << cgal_tight << " of " << pairs << " tight";
  EXPECT_GE(narrower, wide * 95 / 100);
  // The balls decide what the intervals cannot: near ties' meeting points
  // share their x interval, or lie within ulps of a line.
  EXPECT_GT(compared, 100000);
  EXPECT_GT(by_balls, 400);
}

TEST(polygon_property, the_sweeps_meeting_points_hold_at_every_scale_and_clipping) {
  // As above (the meeting points; the comparisons are the test above's), on
  // degenerate, near and force-closure-tie grasps, positions scaled by
  // 10^+-200 (other integers in the frame), and clipping triangles from
  // 2^-20 to 2^200 (the largest cgal_intersection uses).  The frame's balls
  // exist at every such scale: a zero (C1's apex) scaled by 2^-2681 is
  // still 0 (dw_frame.cpp), which once made the positions near 10^200
  // lose all of them.
  mpz_class ten200;
  mpz_ui_pow_ui(ten200.get_mpz_t(), 10, 200);
  int grasps = 0, pairs = 0, tight = 0;
  for (const auto kind : {concur::generate_kind::degenerate, concur::generate_kind::fc_tie, concur::generate_kind::near})
    for (const concur::grasp& base : concur::generate(kind, 16, 31))
      for (const rational& s : std::vector<rational>{rational(1), rational(ten200), rational(1) / rational(ten200)})
        for (const double lambda : {0x1p-20, 0x1p10, 0x1p200}) {
          const concur::grasp g = concur::test::scaled(base, s);
          const concur::detail::prepared p(g);
          if (!p.all_sectors_exist() || !concur::detail::cgal_frame_fits(p)) continue;
          ++grasps;
          EXPECT_NE(p.dw_frame(), nullptr);
          const auto c = concur::detail::check_meeting_points(p, {lambda, 2 * lambda, lambda}, FE_TONEAREST, false);
          EXPECT_EQ(c.enclosing, c.pairs);
          EXPECT_EQ(c.wider, 0);
          if (lambda < 0x1p100) {
            pairs += c.wide;
            tight += c.wide_tight;
          }
        }
  EXPECT_GT(grasps, 200);
  EXPECT_GE(tight, pairs * 9 / 10) << tight << " of " << pairs;
}
