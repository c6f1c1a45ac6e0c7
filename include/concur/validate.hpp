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
};

enum class verdict_kind { criterion = 0, exists = 1, force_closure = 2 };
const char* to_string(verdict_kind v);

/// Why a claimed verdict differs from the exact one.
enum class mismatch_class {
  exact_tie,  ///< a sign the verdict depends on is exactly zero: a boundary case
  near_tie,   ///< a sign was settled only by the exact fallback: no double interval could
  gross       ///< every sign was settled by a double interval: careful float code gets it right
};
const char* to_string(mismatch_class c);

struct mismatch {
  std::string id;
  verdict_kind verdict;
  bool exact, claimed;
  mismatch_class cls;
};

/// [exact][claimed] counts, index 1 = true.
using confusion_matrix = std::array<std::array<std::size_t, 2>, 2>;

struct validation_report {
  std::array<confusion_matrix, 3> matrices{};                  ///< per verdict_kind
  std::array<std::array<std::size_t, 3>, 3> mismatch_counts{};  ///< [verdict][class]
  std::array<std::array<std::size_t, 3>, 3> tie_counts{};       ///< [verdict][class]: all compared grasps by tie level
  std::vector<mismatch> mismatches;
  std::vector<std::string> unknown_ids;    ///< verdicts for grasps not given
  std::vector<std::string> missing_ids;    ///< grasps with no verdict
  std::vector<std::string> duplicate_ids;  ///< ids given more than once
  std::vector<std::string> invalid;        ///< "id: message" for grasps or verdicts that could not be read
  bool clean() const {
    return mismatches.empty() && unknown_ids.empty() && missing_ids.empty() && duplicate_ids.empty() && invalid.empty();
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
validation_report validate_streams(std::istream& grasps, std::istream& verdicts, const read_options& options = {});

/// The text summary `concur validate` prints, or its --json form.
std::string to_text(const validation_report& r);
std::string to_json(const validation_report& r);

}  // namespace concur
