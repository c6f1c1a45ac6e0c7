#pragma once
// One JSON line read strictly and without recursion on its shape: the reader
// behind `concur judge`, `draw` and `validate` (src/json_line.cpp).

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace concur::detail {

/// The deepest nesting of arrays and objects a JSON line may have (a grasp
/// needs 4); deeper lines are refused before any recursive step can run.
constexpr std::size_t max_json_depth = 64;

/// An id's JSON text (valid JSON) as concur echoes and compares it: as
/// written, without the whitespace between tokens, strings with escapes as
/// the JSON library writes them; numbers and key order as written.
std::string canonical_id(std::string_view id_text);

/// A parsed line whose numbers are kept as their text: every JSON number in
/// `dom` is an index into `numbers` (views into the line, which must outlive
/// it), so that 0.1 can be read as 1/10 and 1e400 is not lost to double
/// overflow.  Only the root members asked for are built; any other member's
/// value is null in `dom` (checked as JSON all the same).
struct json_line {
  nlohmann::json dom;
  std::vector<std::string_view> numbers;
  std::string id;  ///< the root object's "id" in canonical form (canonical_id); "" when absent
};

/// Parses one line, building the root members named in `keep` (the id is
/// found by its text): RFC 8259 JSON, no duplicate keys, no NUL byte, at most
/// max_json_depth nested arrays and objects (checked before the JSON library
/// sees the line, so nothing recurses deeper).
/// @throws std::invalid_argument "invalid JSON: ..." saying what and where.
json_line parse_json_line(std::string_view line, const std::vector<std::string_view>& keep);

/// Length of the JSON number (RFC 8259 grammar) starting at s[p], or 0.
std::size_t json_number_length(std::string_view s, std::size_t p);

/// The root members a grasp record needs built: "mu" and "contacts".
extern const std::vector<std::string_view> grasp_members;

}  // namespace concur::detail
