// Validates the float reference (the paper's algorithm in doubles with an
// epsilon) on a generated near-degenerate corpus and prints its error rates
// per verdict and per class of mismatch.
//
//   ./build/examples/validate_float [COUNT [SEED [EPSILON]]]     (default 10000 1 1e-9)
#include <concur/float_reference.hpp>
#include <concur/generate.hpp>
#include <concur/io.hpp>
#include <concur/validate.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  const std::size_t count = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 10000;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::strtoul(argv[2], nullptr, 10)) : 1;
  concur::float_reference::options opt;
  if (argc > 3) opt.epsilon = std::strtod(argv[3], nullptr);
  const auto grasps = concur::generate(concur::generate_kind::near, count, seed);
  const auto report = concur::validate(grasps, [&](const concur::grasp& g) {
    const auto f = concur::float_reference::judge(concur::to_doubles(g), opt);
    return concur::claimed_verdicts{f.verdict, f.polygon.kind == concur::polygon_kind::polygon, f.force_closure};
  });
  std::printf("float reference (epsilon %g) on %zu near-degenerate grasps (concur generate --kind near --seed %u)\n\n",
              opt.epsilon, count, seed);
  std::printf("%-14s %10s   %-28s %-28s %-28s\n", "verdict", "error rate", "exact tie: wrong/of", "near tie: wrong/of",
              "gross: wrong/of");
  for (int v = 0; v < 3; ++v) {
    const auto& m = report.matrices[v];
    const double n = static_cast<double>(m[0][0] + m[0][1] + m[1][0] + m[1][1]);
    const double wrong = static_cast<double>(m[0][1] + m[1][0]);
    std::printf("%-14s %9.2f%%  ", concur::to_string(static_cast<concur::verdict_kind>(v)), 100 * wrong / n);
    for (int c = 0; c < 3; ++c) {
      const std::size_t of = report.tie_counts[v][c], bad = report.mismatch_counts[v][c];
      const std::string cell = std::to_string(bad) + "/" + std::to_string(of) + " (" +
                               (of ? std::to_string(100.0 * static_cast<double>(bad) / static_cast<double>(of)).substr(0, 5)
                                   : std::string("-")) +
                               "%)";
      std::printf(" %-28s", cell.c_str());
    }
    std::printf("\n");
  }
  std::printf("\nexact tie: a decisive sign is exactly zero; near tie: only the exact fallback could settle it;\n"
              "gross: a double interval settled it, so float code without a tolerance should get it right.\n");
  return 0;
}
