// concur: the command-line program.  The contract is docs/cli.md.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "concur/io.hpp"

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  if (engine == "float") options.engine = concur::engine::float_reference;
  if (paper_eq4) options.float_options.formula = concur::float_reference::half_angle_formula::paper;
  std::ios::sync_with_stdio(false);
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
