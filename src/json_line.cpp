// One JSON line read strictly and without recursion on its shape
// (src/json_line.hpp): the reader behind `concur judge`, `draw` and `validate`.
#include "json_line.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace concur {
namespace {

using json = nlohmann::json;

/// A DOM builder that rejects duplicate keys and builds only the root
/// members it is asked to keep: any other member's value is checked as JSON
/// (duplicate keys too) and stands as null in the tree, so that an ignored
/// field or a huge id costs no tree.
class strict_dom : public nlohmann::detail::json_sax_dom_parser<json> {
  using base = nlohmann::detail::json_sax_dom_parser<json>;
  std::vector<std::unordered_set<std::string>> keys_;  // one set per open object: linear in the keys
  const std::vector<std::string_view>& keep_;
  std::size_t depth_ = 0;      // open arrays and objects
  std::size_t skip_ = 0;       // > 0: inside an ignored value that opened at this depth
  bool skip_next_ = false;     // the next value is an ignored member's

  /// A value starts: false when it is not to be built.
  bool build(bool opens) {
    if (skip_) return false;
    if (!skip_next_) return true;
    skip_next_ = false;
    if (opens) skip_ = depth_ + 1;
    return false;
  }
  /// A scalar: built by `add`, or null for an ignored member, or nothing
  /// inside an ignored value.
  template <class Add>
  bool scalar(Add&& add) {
    if (build(false)) return add();
    return skip_ ? true : base::null();
  }
  bool close() {
    if (!skip_) return true;
    if (depth_ + 1 == skip_) {  // the ignored value ends: null in its place
      skip_ = 0;
      base::null();
    }
    return false;
  }

 public:
  strict_dom(json& root, const std::vector<std::string_view>& keep) : base(root, true), keep_(keep) {}
  bool start_object(std::size_t n) {
    keys_.emplace_back();
    const bool b = build(true);
    ++depth_;
    return b ? base::start_object(n) : true;
  }
  bool end_object() {
    keys_.pop_back();
    --depth_;
    return close() ? base::end_object() : true;
  }
  bool start_array(std::size_t n) {
    const bool b = build(true);
    ++depth_;
    return b ? base::start_array(n) : true;
  }
  bool end_array() {
    --depth_;
    return close() ? base::end_array() : true;
  }
  bool key(std::string& k) {
    if (!keys_.back().insert(k).second) throw std::invalid_argument("invalid JSON: duplicate key " + json(k).dump());
    if (skip_) return true;
    if (depth_ == 1 && std::find(keep_.begin(), keep_.end(), k) == keep_.end()) skip_next_ = true;
    return base::key(k);
  }
  bool null() { return scalar([&] { return base::null(); }); }
  bool boolean(bool v) { return scalar([&] { return base::boolean(v); }); }
  bool number_integer(json::number_integer_t v) { return scalar([&] { return base::number_integer(v); }); }
  bool number_unsigned(json::number_unsigned_t v) { return scalar([&] { return base::number_unsigned(v); }); }
  bool number_float(json::number_float_t v, const std::string& t) { return scalar([&] { return base::number_float(v, t); }); }
  bool string(std::string& v) { return scalar([&] { return base::string(v); }); }
  bool binary(json::binary_t& v) { return scalar([&] { return base::binary(v); }); }
};

bool digit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

std::size_t detail::json_number_length(std::string_view s, std::size_t p) {
  const std::size_t b = p, n = s.size();
  if (p < n && s[p] == '-') ++p;
  if (p < n && s[p] == '0') ++p;
  else if (p < n && digit(s[p])) while (p < n && digit(s[p])) ++p;
  else return 0;
  if (p < n && s[p] == '.') {
    if (++p >= n || !digit(s[p])) return 0;
    while (p < n && digit(s[p])) ++p;
  }
  if (p < n && (s[p] == 'e' || s[p] == 'E')) {
    if (++p < n && (s[p] == '+' || s[p] == '-')) ++p;
    if (p >= n || !digit(s[p])) return 0;
    while (p < n && digit(s[p])) ++p;
  }
  return p - b;
}

namespace {

bool json_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/// Does the JSON string token `token` (quotes included) spell `word`?
bool spells(std::string_view token, std::string_view word) {
  if (token.find('\\') == std::string_view::npos)
    return token.size() == word.size() + 2 && token.substr(1, word.size()) == word;
  try {
    return json::parse(token).get_ref<const std::string&>() == word;
  } catch (const json::exception&) {
    return false;  // malformed: the parser reports it
  }
}
bool spells_id(std::string_view token) { return spells(token, "id"); }

/// `text` (a valid JSON value) in concur's canonical form for ids: the
/// whitespace between tokens dropped and strings with escapes written as the
/// JSON library writes them ("\u006e" is "n"); numbers, key order and
/// everything else as written.  JSON values that differ never meet in it.
std::string canonical_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t p = 0; p < text.size();) {
    if (text[p] == '"') {
      const std::size_t b = p++;
      bool escapes = false;
      while (p < text.size() && text[p] != '"') {
        escapes = escapes || text[p] == '\\';
        p += text[p] == '\\' ? 2 : 1;
      }
      p = std::min(p + 1, text.size());
      const std::string_view token = text.substr(b, p - b);
      if (escapes) out += json::parse(token).dump(-1, ' ', false, json::error_handler_t::replace);
      else out.append(token);
    } else {
      if (!json_space(text[p])) out += text[p];
      ++p;
    }
  }
  return out;
}

}  // namespace

namespace detail {

std::string canonical_id(std::string_view id_text) { return canonical_text(id_text); }

const std::vector<std::string_view> grasp_members = {"mu", "contacts"};

json_line parse_json_line(std::string_view line, const std::vector<std::string_view>& keep) {
  json_line doc;
  std::string text;
  text.reserve(line.size());
  // The root object's "id" member is found on the way: its value's span in
  // `line`.  The numbers of members not kept are not recorded (their values
  // are not built, strict_dom).
  std::size_t depth = 0;
  bool root_object = false, expect_key = false, key_is_id = false, key_kept = true;
  std::size_t id_begin = std::string_view::npos, id_end = std::string_view::npos;
  for (std::size_t p = 0; p < line.size();) {
    const char c = line[p];
    if (c == '"') {  // copy a string verbatim, escapes included
      const std::size_t b = p++;
      while (p < line.size() && line[p] != '"') p += line[p] == '\\' ? 2 : 1;
      p = std::min(p + 1, line.size());
      text.append(line.substr(b, p - b));
      if (root_object && depth == 1 && expect_key) {
        const std::string_view token = line.substr(b, p - b);
        key_is_id = spells_id(token);
        key_kept = false;
        for (const std::string_view k : keep) key_kept = key_kept || spells(token, k);
        expect_key = false;
      }
      continue;
    }
    if (c == '{' || c == '[') {
      if (++depth > detail::max_json_depth)
        throw std::invalid_argument("invalid JSON: arrays and objects nested deeper than " +
                                    std::to_string(detail::max_json_depth) + " levels (column " +
                                    std::to_string(p + 1) + ")");
      if (depth == 1 && c == '{') root_object = expect_key = true;
    } else if (c == '}' || c == ']') {
      if (depth == 1 && id_begin != std::string_view::npos && id_end == std::string_view::npos) id_end = p;
      if (depth > 0) --depth;
    } else if (depth == 1 && root_object) {
      if (c == ':' && key_is_id && id_begin == std::string_view::npos) id_begin = p + 1;
      if (c == ',') {
        if (id_begin != std::string_view::npos && id_end == std::string_view::npos) id_end = p;
        expect_key = true;
        key_is_id = false;
        key_kept = true;
      }
    }
    if (c == '-' || digit(c)) {
      const std::size_t len = detail::json_number_length(line, p);
      if (len == 0) {
        std::size_t e = p + 1;
        while (e < line.size() && (digit(line[e]) || std::string_view(".eE+-").find(line[e]) != std::string_view::npos)) ++e;
        throw std::invalid_argument("invalid JSON: malformed number '" + std::string(line.substr(p, std::min<std::size_t>(e - p, 64))) + "'");
      }
      // Spaces keep adjacent tokens apart ("01" must stay two tokens, an error).
      if (root_object && depth >= 1 && !key_kept && !expect_key) {
        text += " 0 ";  // a member not kept: its numbers are never read
      } else {
        text += ' ' + std::to_string(doc.numbers.size()) + ' ';
        doc.numbers.emplace_back(line.substr(p, len));
      }
      p += len;
    } else {
      if (c == '\0')  // the JSON library would take it for the end of the input
        throw std::invalid_argument("invalid JSON: NUL byte at column " + std::to_string(p + 1));
      text += c;
      ++p;
    }
  }
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument("invalid JSON: empty line, expected a grasp object");
  strict_dom dom(doc.dom, keep);
  try {
    json::sax_parse(text, &dom);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto q = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    throw std::invalid_argument("invalid JSON: " + (q == std::string::npos ? what : what.substr(q + 2)));
  }
  if (id_begin != std::string_view::npos && id_end != std::string_view::npos)
    doc.id = canonical_text(line.substr(id_begin, id_end - id_begin));
  return doc;
}

}  // namespace detail

}  // namespace concur
