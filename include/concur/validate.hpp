#pragma once
/// @file validate.hpp
/// Validating someone's float verdicts against concur's exact judgment.

#include "concur/io.hpp"
#include "concur/judge.hpp"

#include <iosfwd>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace concur {

/// The verdicts a float implementation claims for one grasp (any may be absent).
struct claimed_verdicts {
  std::optional<bool> criterion, exists, force_closure;
  /// Each sector's existence (`"sectors": [bool, bool, bool]`) and the
  /// concurrent polygon's kind (`"polygon_kind": "empty|point|segment|polygon"`).
  std::optional<std::array<bool, 3>> sectors;
  std::optional<polygon_kind> kind;
};

enum class verdict_kind { criterion = 0, exists = 1, force_closure = 2 };
const char* to_string(verdict_kind v);

/// Why a claimed verdict differs from the exact one.
enum class mismatch_class {
  exact_tie,  ///< a sign the verdict depends on is exactly zero: a boundary case
  near_tie,   ///< a sign was settled only by the exact fallback: no double interval could
  gross,      ///< every sign settled by a double interval and far from any change in mu: a bug
  /// Every sign was settled by a double interval, but the verdict changes
  /// within a relative friction margin below the threshold
  /// (validate_options::fragile_margin): a linearised cone or a tolerance
  /// moves it.  Decided for mismatches only.  (Last in the enum so that the
  /// other values keep their numbers; in gravity it lies between near_tie
  /// and gross.)
  fragile
};
/// How grave a class is: exact tie 0 < near tie 1 < fragile 2 < gross 3.
int gravity(mismatch_class c);
const char* to_string(mismatch_class c);

struct mismatch {
  std::string id;
  verdict_kind verdict;
  bool exact, claimed;
  mismatch_class cls;
  /// min |mu - b| / mu over the values b of the friction profile where this
  /// verdict changes (for force closure b = mu*); for a per-contact grasp the
  /// same with the common scale (mu = 1).  +inf when the verdict never
  /// changes.  Computed for the mismatches of validate_streams with a
  /// fragile margin > 0.  Exactness: an approximation of an exact distance
  /// (its classification against the threshold is exact).
  std::optional<double> friction_margin;
};

/// [exact][claimed] counts, index 1 = true.
using confusion_matrix = std::array<std::array<std::size_t, 2>, 2>;

/// A mismatch on a sector's existence ("sectors[i]", i 0-based) or on the
/// polygon's kind ("polygon_kind"): the values as text ("true", "segment").
struct value_mismatch {
  std::string id;
  std::string what;
  std::string exact, claimed;
  mismatch_class cls;
};

struct validation_report {
  std::array<confusion_matrix, 3> matrices{};                  ///< per verdict_kind
  std::array<std::array<std::size_t, 4>, 3> mismatch_counts{};  ///< [verdict][class]
  /// [verdict][class]: all compared grasps by tie level (fragile is decided
  /// for mismatches only, so it counts the fragile mismatches here too).
  std::array<std::array<std::size_t, 4>, 3> tie_counts{};
  std::vector<mismatch> mismatches;
  /// Sector existence: one comparison per sector claimed; [class] counts.
  confusion_matrix sector_matrix{};
  std::array<std::size_t, 4> sector_mismatch_counts{};
  /// Polygon kinds: [exact kind][claimed kind] (polygon_kind's order); [class] counts.
  std::array<std::array<std::size_t, 4>, 4> kind_matrix{};
  std::array<std::size_t, 4> kind_mismatch_counts{};
  std::vector<value_mismatch> value_mismatches;
  std::vector<std::string> unknown_ids;    ///< verdicts for grasps not given
  std::vector<std::string> missing_ids;    ///< grasps with no verdict
  std::vector<std::string> duplicate_ids;  ///< ids given more than once
  std::vector<std::string> invalid;        ///< "id: message" for grasps or verdicts that could not be read
  /// Keys of verdict lines that are neither verdicts nor fields of `concur
  /// judge` output (a misspelled "forceClosure" compares nothing):
  /// "verdicts line N (id ID): unknown key ...".
  std::vector<std::string> unknown_keys;
  /// Verdicts given as null (not compared): "verdicts line N (id ID): KEY is null: not compared".
  std::vector<std::string> null_verdicts;
  /// Verdict lines with at least one recognised verdict.  None at all makes
  /// `concur validate` a usage error (exit 2): nothing could be compared.
  std::size_t verdict_lines = 0;
  /// How the grasps' numbers were read: as the nearest binary64 values
  /// (--as-double), or exactly as written.
  bool as_double = false;
  /// Grasps read exactly that hold a number which is not a binary64 value
  /// (0.1, "1/3"): float code judged their roundings, not these values.
  std::size_t not_double_grasps = 0;
  std::size_t grasps_read = 0;  ///< grasp lines read (judged or not compared)
  /// How much the pyramids (contact::edges, docs/pyramids.md) of the
  /// compared grasps narrow their sectors: 1 - half_angle / cone_half_angle
  /// over the pyramid sectors where both exist, as a count, a sum (for the
  /// mean) and the largest.  Exactness: double approximations.
  std::size_t pyramid_sectors = 0;
  double pyramid_narrowing_sum = 0, pyramid_narrowing_max = 0;
  /// No mismatch, nothing unknown, missing, repeated or unreadable; null
  /// verdicts are listed but do not make a report unclean.
  bool clean() const {
    return mismatches.empty() && value_mismatches.empty() && unknown_ids.empty() && missing_ids.empty() &&
           duplicate_ids.empty() &&
           invalid.empty() && unknown_keys.empty();
  }
};

/// The class of a mismatch on a verdict whose computation had this tie level
/// (judge_result::ties).
mismatch_class classify(tie_level level);

/// Adds one grasp's comparison to a report.
void add_comparison(validation_report& report, const std::string& id, const judge_result& exact,
                    const claimed_verdicts& claimed);

/// Validates `claims(g)` against judge(g) for every grasp of the range; ids
/// are the positions in the range.
template <class Range, class Claims>
validation_report validate(const Range& grasps, Claims&& claims) {
  validation_report report;
  std::size_t index = 0;
  for (const auto& g : grasps) add_comparison(report, std::to_string(index++), judge(g), claims(g));
  return report;
}

/// `concur validate`: judges every grasp of a JSON Lines stream and compares
/// the verdicts of a second one, {"id": ..., "criterion": bool?, "exists":
/// bool?, "force_closure": bool?}, matched by id in any order.
/// How validate_streams classes mismatches.
struct validate_options {
  /// A mismatch that would be gross is fragile when its friction margin is
  /// below this (relative; `--fragile-margin`, default 1e-6; 0 turns the
  /// class off).  Costs one friction profile per such mismatch.
  double fragile_margin = 1e-6;
};
validation_report validate_streams(std::istream& grasps, std::istream& verdicts, const read_options& options = {},
                                   const validate_options& classes = {});

/// How a report is printed.
struct report_options {
  /// The text report lists at most this many mismatches (and ids of each
  /// list), then "(+N more)"; the counts are always complete.
  std::size_t max_list = static_cast<std::size_t>(-1);
};

/// The text summary `concur validate` prints, or its --json form (ids as
/// the JSON values they are, exactly as written: 1e400 stays 1e400).
std::string to_text(const validation_report& r, const report_options& options = {});
std::string to_json(const validation_report& r);

/// Whether a report fails a CI gate that tolerates mismatches below
/// `threshold`: a mismatch of class `threshold` or graver (exact tie <
/// near tie < fragile < gross), or anything unknown, missing, repeated or
/// unreadable.
/// clean() is fails(mismatch_class::exact_tie) negated.
bool fails(const validation_report& r, mismatch_class threshold);

}  // namespace concur
