// Prints the paper's application example (ellipsoid, mu = tan 20 deg) as a
// table, from the output of `concur judge examples/data/paper_ellipsoid.jsonl`
// on standard input, next to what the paper claims, and says where they differ.
//
//   ./build/concur judge examples/data/paper_ellipsoid.jsonl | ./build/examples/paper_table
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <string>

namespace {

struct paper_claim {
  const char* sectors;
  const char* verdict;
  const char* note;
};

// The paper's text, Section "Application Example and Discussion".
const std::map<std::string, paper_claim> claims = {
    {"a", {"all three delta_i < 20 deg", "TRUE (a triangular area)",
           "C2 (-sqrt3/2, 2 sqrt3, 0) is not on the ellipsoid; its normal is the inward gradient there.\n"
           "  The paper's 'triangle' comes from its misprinted Eq. (4), which gives psi = 90 deg at delta = 0;\n"
           "  with cos psi = cos alpha / cos delta every psi_i is 20 deg, and the criterion fails at Step 4:\n"
           "  for (2,3,1) and (3,1,2) every point of P_ij lies outside S_k (erratum 2; the polygon itself\n"
           "  is a bounded quadrilateral, see docs/math.md)."}},
    {"b", {"only C2 has delta < 20 deg", "FALSE at Step 1",
           "C1 (1, 2, 2 sqrt2) is not on the ellipsoid; its normal is the inward gradient there.\n"
           "  All three delta_i exceed 20 deg, not only those of C1 and C3 (erratum 2). Same verdict."}},
    {"c", {"all three delta_i >= 20 deg", "FALSE at Step 1", "Agrees with the paper."}},
};

}  // namespace

int main() {
  std::string line;
  int failures = 0;
  std::printf("The paper's ellipsoid (x/3)^2 + (y/4)^2 + (z/3)^2 = 1, mu = tan 20 deg, judged by concur\n");
  std::printf("(irrational coordinates rounded to 21 significant digits; normals = inward gradient)\n\n");
  while (std::getline(std::cin, line)) {
    const auto r = nlohmann::json::parse(line);
    const std::string id = r["id"].is_string() ? r["id"].get<std::string>() : r["id"].dump();
    if (r.contains("error")) {
      std::printf("config %s: error: %s\n", id.c_str(), r["error"].get<std::string>().c_str());
      ++failures;
      continue;
    }
    std::printf("Configuration (%s)\n", id.c_str());
    std::printf("  contact  sector   delta_i [deg]  psi_i [deg]\n");
    // An angle is a number, null (no sector), or a decimal string when it is
    // below binary64's normal range (docs/cli.md).
    auto angle = [](const nlohmann::json& a) -> std::string {
      if (a.is_null()) return "-";
      if (a.is_string()) return a.get<std::string>();
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6f", a.get<double>());
      return buf;
    };
    for (int i = 0; i < 3; ++i) {
      const auto& s = r["sectors"][i];
      std::printf("  C%d       %-7s  %13s  %s\n", i + 1,
                  s["exists"].get<bool>() ? "exists" : (s["tangent"].get<bool>() ? "tangent" : "none"),
                  angle(s["delta_deg"]).c_str(), angle(s["half_angle_deg"]).c_str());
    }
    const auto& c = r["criterion"];
    if (!c["permutations"].empty()) {
      std::printf("  (i,j,k)   inside  boundary  outside  satisfied\n");
      for (const auto& p : c["permutations"])
        std::printf("  (%d,%d,%d)   %6d  %8d  %7d  %s\n", p["i"].get<int>(), p["j"].get<int>(), p["k"].get<int>(),
                    p["inside"].get<int>(), p["boundary"].get<int>(), p["outside"].get<int>(),
                    p["satisfied"].get<bool>() ? "yes" : "no");
    }
    std::string verdict = c["verdict"].get<bool>() ? "TRUE" : "FALSE";
    if (!c["failed_step"].is_null()) verdict += " at Step " + std::to_string(c["failed_step"].get<int>());
    std::printf("  concur verdict: %s\n", verdict.c_str());
    if (auto it = claims.find(id); it != claims.end()) {
      std::printf("  paper says:     %s; %s\n", it->second.sectors, it->second.verdict);
      std::printf("  note: %s\n", it->second.note);
    }
    std::printf("\n");
  }
  return failures ? 1 : 0;
}
