// concur: the command-line program.  The contract is docs/cli.md.
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <gmp.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "concur/draw.hpp"
#include "concur/generate.hpp"
#include "concur/io.hpp"
#include "concur/validate.hpp"
#include "concur/version.hpp"

namespace {

/// A record's id as text for people: a string id unquoted, else its JSON text.
std::string id_name(const std::string& id_json) {
  return id_json.size() >= 2 && id_json.front() == '"' ? nlohmann::json::parse(id_json).get<std::string>() : id_json;
}

/// A file name from a record's id (its JSON text): letters, digits, '.', '_'
/// and '-' kept, anything else '_'; "line-N" when there is nothing to keep.
std::string file_stem(const std::string& id_json, std::size_t line) {
  const std::string text = id_name(id_json);
  std::string stem;
  for (const char ch : text.substr(0, 100)) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-';
    stem += keep ? ch : '_';
  }
  if (id_json == "null" || stem.empty() || stem.front() == '.') stem = "line-" + std::to_string(line) + stem;
  return stem;
}

/// Writes `text` to `file` whole or not at all; returns "" or why not.  The
/// text goes to a new file beside it (O_EXCL: never through a link planted
/// there), which is then renamed over `file` (a symlink at `file` is
/// replaced, not followed).  A failed write leaves no file behind.
std::string write_whole(const std::filesystem::path& file, const std::string& text) {
  static unsigned serial = 0;
  std::string temp;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    temp = file.string() + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(serial++);
    fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  const bool created = fd >= 0;  // `temp` is ours to remove only then
  auto failed = [&](const char* step) {
    const std::string why = "cannot write " + file.string() + " (" + step + "): " + std::strerror(errno);
    if (fd >= 0) close(fd);
    if (created) unlink(temp.c_str());
    return why;
  };
  if (fd < 0) return failed("create");
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return failed("write");
    done += static_cast<std::size_t>(n);
  }
  if (close(fd) != 0) {
    fd = -1;
    return failed("close");
  }
  fd = -1;
  if (std::rename(temp.c_str(), file.c_str()) != 0) return failed("rename");
  return "";
}

/// `concur draw`: one SVG per judged line, one output line per input line.
std::size_t draw_stream(std::istream& in, const std::filesystem::path& dir, const concur::read_options& read,
                        const concur::judge_settings& settings) {
  std::size_t failures = 0, line_no = 0;
  std::set<std::string> used;
  std::string line;
  while (concur::read_line(in, line)) {
    ++line_no;
    const concur::record rec = concur::read_record(line, read);
    nlohmann::ordered_json out;  // the fields after the id, which is echoed as judge echoes it
    auto print = [&] {
      const std::string rest = out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::cout << "{\"id\":" << rec.id << ',' << std::string_view(rest).substr(1) << '\n';
      if (!std::cout.flush()) throw concur::output_error("cannot write the output");  // stop at once
    };
    if (!rec.value) {
      out["error"] = rec.error;
      ++failures;
      print();
      continue;
    }
    std::string stem = file_stem(rec.id, line_no);
    if (!used.insert(stem).second) {
      stem += "-line-" + std::to_string(line_no);  // a repeated id: keep both pictures
      used.insert(stem);
    }
    const std::filesystem::path file = dir / (stem + ".svg");
    try {
      const concur::picture p = concur::draw(*rec.value, {id_name(rec.id), settings});
      if (const std::string why = write_whole(file, p.svg); !why.empty()) throw std::runtime_error(why);
      out["svg"] = file.string();
      out["exists"] = p.judgment.exists();
      out["force_closure"] = p.judgment.forces.force_closure;
    } catch (const std::exception& e) {
      out["error"] = e.what();
      ++failures;
    }
    print();
  }
  return failures;
}

// GMP's limbs in whole cache lines of their own.  tcmalloc's small objects of
// different threads can share a cache line; GMP writes its limbs constantly,
// and with two threads judging, lines written by both cores made GMP's
// routines 3-4 times slower (docs/performance.md).  tcmalloc, which the
// programs link, returns blocks of a multiple of 64 bytes 64-byte aligned
// (checked from 64 to 1024 bytes), so rounding GMP's blocks up to whole lines
// keeps them apart.  A program's choice, like linking tcmalloc: the library
// leaves GMP's allocator alone.
std::size_t line_multiple(std::size_t n) { return (std::max<std::size_t>(n, 1) + 63) & ~std::size_t{63}; }
[[noreturn]] void out_of_memory(std::size_t n) {  // as GMP's own allocator does
  std::fprintf(stderr, "GNU MP: Cannot allocate memory (size=%zu)\n", n);
  std::abort();
}
void* gmp_allocate(std::size_t n) {
  void* p = std::malloc(line_multiple(n));
  if (!p) out_of_memory(n);
  return p;
}
void* gmp_reallocate(void* p, std::size_t, std::size_t n) {
  // Always through realloc (which keeps a block that fits): a block GMP
  // allocated before main() came from its default allocator, unrounded.
  void* q = std::realloc(p, line_multiple(n));
  if (!q) out_of_memory(n);
  return q;
}
void gmp_free(void* p, std::size_t) { std::free(p); }

// Why the CLI cannot read `path`, opened as `in` ("" when it can): a
// directory opens on Linux and fails only at the first read.
std::string cannot_read(const std::string& path, const std::istream& in) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "cannot open " + path + " (a directory)";
  return in ? "" : "cannot open " + path;
}

/// Exit status 3: the output could not be written (docs/cli.md); what was
/// not written is lost, so the program stops at the first failed write.
int output_failed(const char* command) {
  const int e = errno;
  std::cerr << "concur " << command << ": cannot write the output" << (e ? std::string(": ") + std::strerror(e) : "")
            << "\n";
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  mp_set_memory_functions(gmp_allocate, gmp_reallocate, gmp_free);
  CLI::App app{"concur: exact judgments of three-finger frictional grasps"};
  app.set_version_flag("--version", std::string("concur ") + concur::version);
  app.require_subcommand(1);

  CLI::App* judge = app.add_subcommand("judge", "judge JSON Lines grasps, one output line per input line");
  std::string input = "-";
  concur::judge_options options;
  std::string engine = "exact";
  bool paper_eq4 = false;
  judge->add_option("FILE", input, "input file, or - for standard input")->capture_default_str();
  const char* outward_help = "normals point out of the object (as most mesh and grasp libraries store them)";
  judge->add_flag("--outward-normals", options.read.outward_normals, outward_help);
  judge->add_flag("--as-double", options.read.as_double,
                  "round every input number to the nearest binary64 before judging");
  judge->add_option("--engine", engine, "exact (default) or float (the paper's algorithm in doubles)")
      ->check(CLI::IsMember({"exact", "float"}));
  judge->add_option("--epsilon", options.float_options.epsilon, "tolerance of the float engine")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0)
              return "--epsilon: expected a finite number >= 0, got " + text;
            return "";
          },
          "FINITE >= 0"));
  judge->add_flag("--paper-eq4", paper_eq4, "float engine: the paper's printed Eq. (4) instead of the corrected one");
  bool fast = false;
  judge->add_flag("--fast", fast, "every field from the filtered exact layer alone (no CGAL Boolean polygon)");
  bool allow_duplicates = false;
  judge->add_flag("--allow-duplicate-ids", allow_duplicates,
                  "do not check that ids are unique (memory then stays flat in the number of lines)");
  judge->add_option("--max-line-bytes", options.max_line_bytes,
                    "a longer line is an error line, never read into memory (default 16 MiB)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40));
  judge->add_option("--threads", options.threads, "worker threads (output order is kept)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 256u));

  judge->add_flag("--critical-mu", options.critical_mu,
                  "add the exact critical friction coefficients mu* and mu_T* to each line (\"critical_mu\")");
  judge->add_flag("--certificate", options.certificate,
                  "add an exact certificate of the force-closure verdict, checkable in rationals (\"certificate\")");
  judge->add_option("--digits", options.digits, "significant digits of the critical values' \"decimal\" (1-1000)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));

  CLI::App* prof = app.add_subcommand("profile", "the friction profile of each grasp: every breakpoint over mu, exactly");
  std::string profile_input = "-";
  prof->add_option("FILE", profile_input, "input file, or - for standard input")->capture_default_str();
  prof->add_flag("--outward-normals", options.read.outward_normals, outward_help);
  prof->add_flag("--as-double", options.read.as_double,
                 "round every input number to the nearest binary64 before judging");
  prof->add_option("--digits", options.digits, "significant digits of each breakpoint's \"decimal\" (1-1000)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  prof->add_option("--threads", options.threads, "worker threads (output order is kept)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 256u));
  prof->add_flag("--allow-duplicate-ids", allow_duplicates, "do not check that ids are unique");

  CLI::App* gen = app.add_subcommand("generate", "write reproducible certified test grasps (JSON Lines)");
  std::string kind = "random";
  std::size_t count = 100;
  std::uint32_t seed = 1;
  gen->add_option("--kind", kind, "random, degenerate, near, tangent or fc-tie (mu exactly the critical mu*)")
      ->check(CLI::IsMember({"random", "degenerate", "near", "tangent", "fc-tie"}))
      ->capture_default_str();
  gen->add_option("--count", count, "how many grasps")->capture_default_str()->check(CLI::NonNegativeNumber);
  gen->add_option("--seed", seed, "random seed; the same seed gives the same file")->capture_default_str();
  bool gen_as_double = false, gen_outward = false;
  std::size_t gen_pyramid = 0;
  gen->add_option("--pyramid", gen_pyramid,
                  "give every contact an M-edge friction pyramid inscribed in its cone (doubles, as float code builds "
                  "it), judged under the pyramid model")
      ->check(CLI::Range(std::size_t{3}, concur::max_pyramid_edges));
  gen->add_flag("--outward-normals", gen_outward, "write every normal pointing out of the object (read with --outward-normals)");
  gen->add_flag("--as-double", gen_as_double,
                "every number a binary64 value (the grasp rounded as float code reads it), written as its shortest "
                "decimal and certified for that value: read the file with --as-double");

  CLI::App* drw = app.add_subcommand("draw", "draw each grasp in its contact plane, one SVG file per line");
  std::string draw_input = "-", out_dir;
  drw->add_option("FILE", draw_input, "input file, or - for standard input")->capture_default_str();
  drw->add_option("--out", out_dir, "directory for the SVG files (created if missing)")->required();
  drw->add_flag("--outward-normals", options.read.outward_normals, outward_help);
  drw->add_flag("--as-double", options.read.as_double,
                "round every input number to the nearest binary64 before judging");
  drw->add_flag("--fast", fast, "judge with the filtered exact layer alone (same verdicts)");

  CLI::App* val = app.add_subcommand("validate", "compare float verdicts with exact judgments");
  std::string grasps_file, verdicts_file;
  bool as_json = false;
  val->add_option("GRASPS", grasps_file, "JSON Lines grasps")->required();
  val->add_option("VERDICTS", verdicts_file, "JSON Lines {id, criterion?, exists?, force_closure?}")->required();
  val->add_flag("--json", as_json, "print the summary as JSON");
  val->add_flag("--as-double", options.read.as_double, "read the grasps' numbers as the nearest binary64");
  val->add_flag("--outward-normals", options.read.outward_normals, outward_help);
  concur::report_options report;
  val->add_option("--max-list", report.max_list, "list at most N mismatches (and ids of each list); counts stay complete")
      ->check(CLI::NonNegativeNumber);
  std::string fail_on = "exact";
  val->add_option("--fail-on", fail_on,
                  "exit 1 on mismatches of this class or graver: exact (every mismatch, the default), near "
                  "(near ties, fragile and gross), fragile (fragile and gross), gross (gross only); unknown, "
                  "missing, repeated or unreadable lines always")
      ->check(CLI::IsMember({"exact", "near", "fragile", "gross"}))
      ->capture_default_str();
  concur::validate_options classes;
  val->add_option("--fragile-margin", classes.fragile_margin,
                  "a would-be gross mismatch whose verdict changes within this relative change of mu is "
                  "fragile (default 1e-6; 0: no fragile class)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e300));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  if (engine == "float") options.engine = concur::engine::float_reference;
  if (options.critical_mu && options.engine != concur::engine::exact) {
    std::cerr << "concur judge: --critical-mu needs the exact engine (it is computed exactly)\n";
    return 2;
  }
  if (options.certificate && options.engine != concur::engine::exact) {
    std::cerr << "concur judge: --certificate needs the exact engine (it certifies the exact verdict)\n";
    return 2;
  }
  if (prof->parsed()) {  // the judge pipeline, each line's profile instead of its judgment
    options.profile = true;
    input = profile_input;
  }
  options.settings.boolean_polygon = !fast;
  options.unique_ids = !allow_duplicates;
  options.progress = isatty(fileno(stderr)) != 0;  // count and rate on a terminal only
  if (paper_eq4) options.float_options.formula = concur::float_reference::half_angle_formula::paper;
  std::ios::sync_with_stdio(false);
  if (gen->parsed() && gen_pyramid > 0 && kind == "fc-tie") {
    std::cerr << "concur generate: --kind fc-tie cannot take --pyramid: the tie is of the circular cones' mu*\n";
    return 2;
  }
  if (gen->parsed() && gen_as_double && kind == "fc-tie") {
    std::cerr << "concur generate: --kind fc-tie cannot be --as-double: rounding to binary64 moves mu* off the tie\n";
    return 2;
  }
  if (gen->parsed()) {
    const concur::generate_kind k = kind == "random"       ? concur::generate_kind::random
                                    : kind == "degenerate" ? concur::generate_kind::degenerate
                                    : kind == "near"       ? concur::generate_kind::near
                                    : kind == "fc-tie"     ? concur::generate_kind::fc_tie
                                                           : concur::generate_kind::tangent;
    concur::generator source(k, seed);  // one grasp at a time: memory flat in the count
    for (std::size_t n = 0; n < count; ++n) {
      const std::string id = kind + "-" + std::to_string(seed) + "-" + std::to_string(n);
      // A grasp whose rounding is not a valid grasp (contacts rounded onto
      // one line) or whose pyramid is not is replaced by the next one:
      // `count` lines all the same.
      std::optional<concur::grasp> g;
      while (!g) {
        try {
          concur::grasp x = source.next();
          if (gen_as_double) x = concur::rounded_to_doubles(x);
          g = gen_pyramid > 0 ? concur::with_pyramids(x, gen_pyramid) : std::move(x);
        } catch (const std::invalid_argument&) {
        }
      }
      std::cout << (gen_as_double ? concur::certified_double_record(id, *g, gen_outward)
                                  : concur::certified_record(id, *g, gen_outward))
                << '\n';
      if (!std::cout) return output_failed("generate");
    }
    std::cout.flush();
    return std::cout ? 0 : output_failed("generate");
  }
  if (val->parsed()) {
    std::ifstream g(grasps_file), v(verdicts_file);
    for (const std::string& why : {cannot_read(grasps_file, g), cannot_read(verdicts_file, v)})
      if (!why.empty()) {
        std::cerr << "concur validate: " << why << "\n";
        return 2;
      }
    const concur::validation_report r = concur::validate_streams(g, v, options.read, classes);
    std::cout << (as_json ? concur::to_json(r) + "\n" : concur::to_text(r, report));
    if (!std::cout.flush()) return output_failed("validate");
    if (r.verdict_lines == 0) {  // nothing compared: a gate must not pass on it
      std::cerr << "concur validate: " << verdicts_file
                << " has no recognised verdict (criterion, exists or force_closure, true or false): nothing compared\n";
      return 2;
    }
    const concur::mismatch_class threshold = fail_on == "gross"     ? concur::mismatch_class::gross
                                             : fail_on == "fragile" ? concur::mismatch_class::fragile
                                             : fail_on == "near"    ? concur::mismatch_class::near_tie
                                                                    : concur::mismatch_class::exact_tie;
    return concur::fails(r, threshold) ? 1 : 0;
  }
  std::size_t failures = 0;
  if (drw->parsed()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec || !std::filesystem::is_directory(out_dir)) {
      std::cerr << "concur draw: cannot create directory " << out_dir << "\n";
      return 2;
    }
    try {
      if (draw_input == "-") {
        failures = draw_stream(std::cin, out_dir, options.read, options.settings);
      } else {
        std::ifstream in(draw_input);
        if (const std::string why = cannot_read(draw_input, in); !why.empty()) {
          std::cerr << "concur draw: " << why << "\n";
          return 2;
        }
        failures = draw_stream(in, out_dir, options.read, options.settings);
      }
    } catch (const concur::output_error&) {
      return output_failed("draw");
    }
  }
  if (judge->parsed() || prof->parsed()) {
    const char* command = prof->parsed() ? "profile" : "judge";
    if (input == "-") {
      try {
        failures = concur::judge_stream(std::cin, std::cout, options);
      } catch (const concur::output_error& e) {
        std::cerr << "concur " << command << ": " << e.what() << "\n";  // with the writing thread's errno
        return 3;
      } catch (const std::exception& e) {
        std::cout.flush();
        std::cerr << "concur judge: standard input: " << e.what() << "\n";
        return 2;
      }
    } else {
      // 256 KiB reads instead of the default buffer's 8 KiB (fewer system calls).
      std::vector<char> buffer(1u << 18);
      std::ifstream in;
      in.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      in.open(input);
      if (const std::string why = cannot_read(input, in); !why.empty()) {
        std::cerr << "concur " << command << ": " << why << "\n";
        return 2;
      }
      try {
        failures = concur::judge_stream(in, std::cout, options);
      } catch (const concur::output_error& e) {
        std::cerr << "concur " << command << ": " << e.what() << "\n";  // with the writing thread's errno
        return 3;
      } catch (const std::exception& e) {  // the input failed mid-stream; what was judged is out
        std::cout.flush();
        std::cerr << "concur " << command << ": " << input << ": " << e.what() << "\n";
        return 2;
      }
    }
  }
  if (!std::cout.flush()) return output_failed(judge->parsed() ? "judge" : prof->parsed() ? "profile" : "draw");
  return failures > 0 ? 1 : 0;
}
