// Validation of float verdicts, and the generator of certified grasps.
#include <concur/generate.hpp>
#include <concur/io.hpp>
#include <concur/validate.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

#include "support.hpp"

TEST(validate, flipped_verdicts_on_generic_grasps_are_exactly_the_gross_mismatches) {
  concur::test::random_grasps gen(8);
  std::vector<concur::grasp> grasps;
  while (grasps.size() < 200) {
    concur::grasp g = gen.next();
    if (concur::judge(g).exact_fallbacks == 0) grasps.push_back(g);  // generic: every sign filtered
  }
  // Claims: the exact verdicts, with criterion flipped on every 7th grasp and
  // force_closure on every 11th.
  std::size_t index = 0;
  std::set<std::pair<std::string, int>> flipped;
  const auto report = concur::validate(grasps, [&](const concur::grasp& g) {
    const auto j = concur::judge(g);
    concur::claimed_verdicts c{j.criterion.verdict, j.exists(), j.forces.force_closure};
    if (index % 7 == 0) {
      c.criterion = !*c.criterion;
      flipped.insert({std::to_string(index), 0});
    }
    if (index % 11 == 0) {
      c.force_closure = !*c.force_closure;
      flipped.insert({std::to_string(index), 2});
    }
    ++index;
    return c;
  });
  std::set<std::pair<std::string, int>> reported;
  for (const auto& m : report.mismatches) {
    EXPECT_EQ(m.cls, concur::mismatch_class::gross) << m.id;
    reported.insert({m.id, static_cast<int>(m.verdict)});
  }
  EXPECT_EQ(reported, flipped);
  EXPECT_EQ(report.mismatch_counts[0][2], (200 + 6) / 7);
  EXPECT_EQ(report.mismatch_counts[2][2], (200 + 10) / 11);
  EXPECT_EQ(report.mismatch_counts[1][2], 0u);
  std::size_t compared = 0;
  for (const auto& row : report.matrices[0])
    for (std::size_t n : row) compared += n;
  EXPECT_EQ(compared, 200u);
}

TEST(validate, ids_in_any_order_and_unknown_missing_duplicate_ids_are_reported) {
  const auto grasps = concur::generate(concur::generate_kind::random, 4, 3);
  std::stringstream gs, vs;
  for (std::size_t n = 0; n < grasps.size(); ++n) gs << concur::certified_record("g" + std::to_string(n), grasps[n]) << "\n";
  gs << concur::certified_record("g1", grasps[1]) << "\n";  // duplicate grasp id
  gs << "{\"id\": \"bad\", \"mu\": -1, \"contacts\": []}\n";
  const auto truth = concur::judge(grasps[2]);
  vs << "{\"id\": \"zzz\", \"criterion\": true}\n"  // unknown
     << "{\"id\": \"g2\", \"criterion\": " << (truth.criterion.verdict ? "false" : "true") << "}\n"
     << "{\"id\": \"g0\", \"exists\": " << (concur::judge(grasps[0]).exists() ? "true" : "false") << "}\n"
     << "{\"id\": \"g1\", \"force_closure\": 3}\n";  // unreadable verdict
  const auto r = concur::validate_streams(gs, vs);
  ASSERT_EQ(r.mismatches.size(), 1u);
  EXPECT_EQ(r.mismatches[0].id, "\"g2\"");
  EXPECT_EQ(r.unknown_ids, std::vector<std::string>{"\"zzz\""});
  EXPECT_EQ(r.missing_ids, (std::vector<std::string>{"\"g1\"", "\"g3\""}));
  EXPECT_EQ(r.duplicate_ids, std::vector<std::string>{"\"g1\""});
  ASSERT_EQ(r.invalid.size(), 2u);  // the bad verdict and the bad grasp
  EXPECT_FALSE(r.clean());
  const auto j = nlohmann::json::parse(concur::to_json(r));
  EXPECT_EQ(j["verdicts"]["criterion"]["compared"], 1);
  EXPECT_EQ(j["mismatches"][0]["class"], r.mismatches[0].cls == concur::mismatch_class::gross ? "gross"
                                         : r.mismatches[0].cls == concur::mismatch_class::near_tie ? "near_tie"
                                                                                                   : "exact_tie");
}

TEST(generate, degenerate_grasps_are_exactly_degenerate) {
  for (auto kind : {concur::generate_kind::degenerate, concur::generate_kind::tangent}) {
    for (const auto& g : concur::generate(kind, 200, 5)) {
      const auto j = concur::judge(g);
      bool degenerate = false;
      for (const auto& s : j.sectors) degenerate |= s.tangent;
      for (const auto& p : j.criterion.permutations) degenerate |= p.boundary > 0;
      degenerate |= j.polygons.concurrent.kind == concur::polygon_kind::point ||
                    j.polygons.concurrent.kind == concur::polygon_kind::segment;
      EXPECT_TRUE(degenerate);
      if (kind == concur::generate_kind::tangent) EXPECT_TRUE(j.sectors[0].tangent);
    }
  }
}

TEST(generate, near_grasps_are_off_every_tie_but_close) {
  int near_ties = 0, n = 0;
  for (const auto& g : concur::generate(concur::generate_kind::near, 200, 5)) {
    const auto j = concur::judge(g);
    near_ties += j.exact_fallbacks > 0;
    ++n;
  }
  EXPECT_EQ(n, 200);
  EXPECT_GT(near_ties, 100);  // most need the exact fallback somewhere
}

TEST(generate, seeds_reproduce_records_byte_for_byte) {
  for (auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate, concur::generate_kind::near,
                    concur::generate_kind::tangent}) {
    std::string a, b, c;
    for (const auto& g : concur::generate(kind, 30, 42)) a += concur::certified_record("x", g) + "\n";
    for (const auto& g : concur::generate(kind, 30, 42)) b += concur::certified_record("x", g) + "\n";
    for (const auto& g : concur::generate(kind, 30, 43)) c += concur::certified_record("x", g) + "\n";
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
  }
  // The records are valid judge input whose judgment is the certified one.
  const auto g = concur::generate(concur::generate_kind::degenerate, 1, 9)[0];
  const auto rec = nlohmann::json::parse(concur::certified_record("y", g));
  bool failed = true;
  auto out = nlohmann::json::parse(concur::judge_line(rec.dump(), concur::read_options{}, failed));
  EXPECT_FALSE(failed);
  out.erase("id");
  EXPECT_EQ(out, rec["certified"]);
}
