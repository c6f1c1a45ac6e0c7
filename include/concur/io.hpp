#pragma once
/// @file io.hpp
/// The JSON Lines contract of `concur judge` (docs/design.md section 3, docs/cli.md).

#include "concur/float_options.hpp"
#include "concur/grasp.hpp"
#include "concur/judge.hpp"

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace concur {

/// How input numbers are read.
struct read_options {
  /// Round every number to the nearest binary64 first (to certify exactly
  /// what a float program sees).  Otherwise a JSON number is the exact decimal
  /// it spells (0.1 is 1/10).
  bool as_double = false;
  /// The normals point out of the object (`--outward-normals`): each is
  /// negated on reading, exactly, and the grasp judged with inward normals.
  bool outward_normals = false;
};

/// Which implementation judges.
enum class engine {
  exact,  ///< concur's exact judge (the default)
  float_reference  ///< the paper in doubles (float_reference.hpp), through the same contract
};

struct judge_options {
  read_options read;
  concur::engine engine = concur::engine::exact;
  float_reference::options float_options;
  judge_settings settings;  ///< settings.boolean_polygon = false is `--fast`
  unsigned threads = 1;     ///< judge_stream: threads judging, the caller's among them (output order is kept)
  bool progress = false;    ///< judge_stream: count, rate and ETA on stderr
  /// judge_stream: a line repeating an earlier line's id gets an error line
  /// (`--allow-duplicate-ids` turns this off).  Costs about (id length + 10)
  /// bytes per distinct id.
  bool unique_ids = true;
  /// A line longer than this many bytes is not read into memory: it gives
  /// the error line {"id":null,"error":"line of N bytes, longer than the
  /// limit of M bytes: not read"} (`--max-line-bytes`).  Peak memory is about
  /// 40 times the longest line judged, for one line at a time: lines over
  /// 64 KiB are parsed one after another, whatever the thread count.
  std::size_t max_line_bytes = std::size_t{16} << 20;
  /// `judge --critical-mu`: each judged line also gets a "critical_mu" object
  /// (docs/cli.md, docs/critical-friction.md), computed exactly (the exact
  /// engine only).
  bool critical_mu = false;
  /// `judge --certificate`: each judged line also gets a "certificate"
  /// object, an exact certificate of the force-closure verdict checkable in
  /// rationals (certificate.hpp, docs/certificates.md; the exact engine only).
  bool certificate = false;
  /// `concur profile`: each line is the friction profile instead of the
  /// judgment (same reading, errors, threads and order).
  bool profile = false;
  /// Significant digits of the "decimal" fields of critical_mu and profile
  /// (`--digits`, 1 to 1000).
  int digits = 17;
};

/// Parses one grasp record: {"id": any, "mu": NUM, "contacts": [{"position":
/// [x,y,z], "normal": [x,y,z], "mu": NUM?} x3]}; NUM is a JSON number or a
/// string holding an integer, a decimal or p/q.
/// @throws std::invalid_argument naming the field (e.g. "contacts[1].normal[2]")
///         and the offending value, for malformed JSON too.
grasp parse_grasp(std::string_view line, const read_options& options = {});

/// One record read from a JSON Lines grasp file: its id (its JSON text in
/// canonical form, docs/cli.md: as written without the whitespace between
/// tokens, escaped strings normalised; "null" when absent or unreadable) and
/// the grasp, or the error message.
struct record {
  std::string id;
  std::optional<grasp> value;
  std::string error;
};
record read_record(std::string_view line, const read_options& options = {});

/// Judges one input line and returns one output line (no newline): the
/// contract's object, or {"id": ..., "error": "..."} when the line cannot be
/// judged.  `failed` is set to whether it could not.
std::string judge_line(std::string_view line, const read_options& options, bool& failed);
std::string judge_line(std::string_view line, const judge_options& options, bool& failed);

/// The contract's JSON object for a judgment, without the "id" field.
std::string judgment_json(const judge_result& r);

/// The "critical_mu" object of `judge --critical-mu` for g, and the object
/// of a `concur profile` line without its "id" (docs/cli.md); `digits`
/// significant digits in each "decimal" (1 to 1000).  Exactness: see
/// critical_friction.hpp.
std::string critical_mu_json(const grasp& g, int digits = 17);
std::string profile_json(const grasp& g, int digits = 17);

/// Reads the next line of a JSON Lines stream into `line`, as every reader of
/// concur splits them (judge_stream, validate, draw): std::getline's lines
/// (a last line without '\n' counts), one '\r' before the '\n' dropped.
/// Returns false at the end of the input.
bool read_line(std::istream& in, std::string& line);

/// Writing the output failed (a full disk, a closed pipe): thrown by
/// judge_stream at the first failed write, after which nothing more is
/// judged.  The CLI exits with status 3 (docs/cli.md).
struct output_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Judges a JSON Lines stream: one output line per input line, in order.
/// Lines are split as std::getline splits them (a last line without '\n'
/// counts; one '\r' before the '\n' is dropped).  Each of the `threads`
/// threads (the caller and threads - 1 more) reads the next block of whole
/// lines (about 32 KiB), judges it and hands it back; blocks are written in
/// input order by one thread at a time.  At most 8 blocks per thread are read
/// ahead of the one written next, so that memory stays flat in the input
/// size.  When no more input can be read without waiting (a client that
/// sends a line and waits for its answer), the whole lines read so far make
/// a block of their own and their answers are written and flushed at once.
/// Returns the number of lines that could not be judged (error lines).
/// @throws output_error at the first write to `out` that fails (`out` is
///         flushed after every run of blocks written), stopping every thread.
/// @throws std::runtime_error when reading `in` fails (an I/O error, `in` a
///         directory), after the lines of every block read before the failing
///         one are judged and written; and what a thread met outside a line's
///         judgment (e.g. std::bad_alloc growing a buffer), after every thread
///         has stopped.
std::size_t judge_stream(std::istream& in, std::ostream& out, const read_options& options);
std::size_t judge_stream(std::istream& in, std::ostream& out, const judge_options& options);

/// judge_stream for one partition of a larger stream (docs/scale-out.md):
/// the same output lines, threads and memory bound, except that ids are not
/// checked for uniqueness (the caller sees the whole stream and does that):
/// `ids` receives, in input order, each line's id as judge_stream compares
/// them (its canonical JSON text, "" when it has none or it is unreadable).
/// Throws as judge_stream does.  Returns the number of error lines.
std::size_t judge_block(std::istream& in, std::ostream& out, const judge_options& options,
                        std::vector<std::string>& ids);

}  // namespace concur
