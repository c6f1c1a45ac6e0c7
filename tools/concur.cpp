// concur: the command-line program.  The contract is docs/cli.md.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "concur/generate.hpp"
#include "concur/io.hpp"
#include "concur/validate.hpp"

int main(int argc, char** argv) {
  CLI::App app{"concur: exact judgments of three-finger frictional grasps"};
  app.require_subcommand(1);

  CLI::App* judge = app.add_subcommand("judge", "judge JSON Lines grasps, one output line per input line");
  std::string input = "-";
  concur::judge_options options;
  std::string engine = "exact";
  bool paper_eq4 = false;
  judge->add_option("FILE", input, "input file, or - for standard input")->capture_default_str();
  judge->add_flag("--as-double", options.read.as_double,
                  "round every input number to the nearest binary64 before judging");
  judge->add_option("--engine", engine, "exact (default) or float (the paper's algorithm in doubles)")
      ->check(CLI::IsMember({"exact", "float"}));
  judge->add_option("--epsilon", options.float_options.epsilon, "tolerance of the float engine")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  judge->add_flag("--paper-eq4", paper_eq4, "float engine: the paper's printed Eq. (4) instead of the corrected one");
  bool fast = false;
  judge->add_flag("--fast", fast, "every field from the filtered exact layer alone (no CGAL Boolean polygon)");
  judge->add_option("--threads", options.threads, "worker threads (output order is kept)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 256u));

  CLI::App* gen = app.add_subcommand("generate", "write reproducible certified test grasps (JSON Lines)");
  std::string kind = "random";
  std::size_t count = 100;
  std::uint32_t seed = 1;
  gen->add_option("--kind", kind, "random, degenerate, near or tangent")
      ->check(CLI::IsMember({"random", "degenerate", "near", "tangent"}))
      ->capture_default_str();
  gen->add_option("--count", count, "how many grasps")->capture_default_str();
  gen->add_option("--seed", seed, "random seed; the same seed gives the same file")->capture_default_str();

  CLI::App* val = app.add_subcommand("validate", "compare float verdicts with exact judgments");
  std::string grasps_file, verdicts_file;
  bool as_json = false;
  val->add_option("GRASPS", grasps_file, "JSON Lines grasps")->required();
  val->add_option("VERDICTS", verdicts_file, "JSON Lines {id, criterion?, exists?, force_closure?}")->required();
  val->add_flag("--json", as_json, "print the summary as JSON");
  val->add_flag("--as-double", options.read.as_double, "read the grasps' numbers as the nearest binary64");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  if (engine == "float") options.engine = concur::engine::float_reference;
  options.settings.boolean_polygon = !fast;
  options.progress = isatty(fileno(stderr)) != 0;  // count and rate on a terminal only
  if (paper_eq4) options.float_options.formula = concur::float_reference::half_angle_formula::paper;
  std::ios::sync_with_stdio(false);
  if (gen->parsed()) {
    const concur::generate_kind k = kind == "random"       ? concur::generate_kind::random
                                    : kind == "degenerate" ? concur::generate_kind::degenerate
                                    : kind == "near"       ? concur::generate_kind::near
                                                           : concur::generate_kind::tangent;
    std::size_t n = 0;
    for (const auto& g : concur::generate(k, count, seed))
      std::cout << concur::certified_record(kind + "-" + std::to_string(seed) + "-" + std::to_string(n++), g) << '\n';
    return std::cout ? 0 : 1;
  }
  if (val->parsed()) {
    std::ifstream g(grasps_file), v(verdicts_file);
    if (!g || !v) {
      std::cerr << "concur validate: cannot open " << (!g ? grasps_file : verdicts_file) << "\n";
      return 2;
    }
    const concur::validation_report r = concur::validate_streams(g, v, options.read);
    std::cout << (as_json ? concur::to_json(r) + "\n" : concur::to_text(r));
    return r.clean() ? 0 : 1;
  }
  std::size_t failures = 0;
  if (judge->parsed()) {
    if (input == "-") {
      failures = concur::judge_stream(std::cin, std::cout, options);
    } else {
      std::ifstream in(input);
      if (!in) {
        std::cerr << "concur judge: cannot open " << input << "\n";
        return 2;
      }
      failures = concur::judge_stream(in, std::cout, options);
    }
  }
  if (!std::cout) {
    std::cerr << "concur: error writing output\n";
    return 1;
  }
  return failures > 0 ? 1 : 0;
}
