// The JSON Lines reader: a DOM-free reader for the usual shape of a line,
// and the full reader (strict JSON, json_line.hpp) that names the field in
// its messages when the first gives up.
#include "concur/io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <istream>
#include <stdexcept>
#include <string>

#include "grasp_access.hpp"
#include "io_detail.hpp"
#include "json_line.hpp"

namespace concur {
namespace {

using json = nlohmann::json;

using document = detail::json_line;
document parse_json(std::string_view line) { return detail::parse_json_line(line, detail::grasp_members); }

/// `--as-double`'s value of a number's text without its exact rational:
/// std::from_chars rounds a decimal to the nearest double, ties to even, as
/// nearest_double does (MPFR, RNDN, subnormals included).  Only for a JSON
/// number of at most 64 characters whose nearest double is finite and not
/// zero, so that what the exact reading refuses (an exponent beyond
/// +-100000, overflow) still reaches it and its message; false otherwise.
bool nearest_double_of(std::string_view text, double& out) {
  if (text.size() > 64 || detail::json_number_length(text, 0) != text.size()) return false;
  double d = 0;
  const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), d);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(d) || d == 0) return false;
  out = d;
  return true;
}

/// Reads the values of a document.
struct reader {
  const document& doc;
  const read_options& opt;

  std::string_view text_of(const json& number) const { return doc.numbers.at(number.get<std::size_t>()); }

  /// The value as it was written (numbers by their text), shortened.
  std::string render(const json& v) const {
    std::string s;
    if (v.is_number()) s = std::string(text_of(v));
    else if (v.is_array() || v.is_object()) {
      s = v.is_array() ? "[" : "{";
      bool first = true;
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!first) s += ",";
        first = false;
        if (v.is_object()) s += json(it.key()).dump() + ":";
        s += render(it.value());
        if (s.size() > 80) break;
      }
      s += v.is_array() ? "]" : "}";
    } else s = v.dump();
    return s.size() > 64 ? s.substr(0, 64) + "..." : s;
  }

  rational number(const json& v, const std::string& field) const {
    if (!v.is_number() && !v.is_string()) fail(field, "expected a number or a string holding one, got " + render(v));
    const std::string_view text = v.is_number() ? text_of(v) : std::string_view(v.get_ref<const std::string&>());
    double d = 0;
    if (opt.as_double && nearest_double_of(text, d)) return rational(d);
    rational q = parse_rational(text, field);
    if (opt.as_double) q = rational(nearest_double(q, field));
    return q;
  }

  vector_3 vector(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected an array of 3 numbers, got " + render(v));
    vector_3 r;
    for (std::size_t d = 0; d < 3; ++d) r[d] = number(v[d], field + "[" + std::to_string(d) + "]");
    return r;
  }

  /// A pyramid's edges: an array of 3-vectors, at most max_pyramid_edges
  /// read (the count is checked before any is).
  std::vector<vector_3> edges(const json& v, const std::string& field) const {
    if (!v.is_array()) fail(field, "expected an array of [x, y, z] edge directions, got " + render(v));
    if (v.size() < 3 || v.size() > max_pyramid_edges)
      fail(field, "a pyramid needs 3 to " + std::to_string(max_pyramid_edges) + " edges, got " +
                      std::to_string(v.size()));
    std::vector<vector_3> out;
    out.reserve(v.size());
    for (std::size_t j = 0; j < v.size(); ++j) out.push_back(vector(v[j], field + "[" + std::to_string(j) + "]"));
    return out;
  }

  grasp record() const {
    const json& root = doc.dom;
    if (!root.is_object()) fail("record", "expected a JSON object, got " + render(root));
    member(root, "id", "");
    const rational mu = number(member(root, "mu", ""), "mu");
    const json& cs = member(root, "contacts", "");
    if (!cs.is_array() || cs.size() != 3)
      fail("contacts", "expected an array of 3 contacts, got " +
                           (cs.is_array() ? std::to_string(cs.size()) + " elements" : render(cs)));
    std::array<contact, 3> contacts;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string at = "contacts[" + std::to_string(i) + "]";
      const json& c = cs[i];
      if (!c.is_object()) fail(at, "expected an object, got " + render(c));
      contacts[i].position = vector(member(c, "position", at), at + ".position");
      contacts[i].inward_normal = vector(member(c, "normal", at), at + ".normal");
      if (auto it = c.find("mu"); it != c.end()) contacts[i].friction_coefficient = number(*it, at + ".mu");
      if (auto it = c.find("edges"); it != c.end()) contacts[i].edges = edges(*it, at + ".edges");
    }
    return grasp(std::move(contacts), mu);
  }

  [[noreturn]] static void fail(const std::string& field, const std::string& what) {
    throw std::invalid_argument(field + ": " + what);
  }
  static const json& member(const json& obj, const char* name, const std::string& field) {
    auto it = obj.find(name);
    if (it == obj.end()) fail(field.empty() ? std::string(name) : field + "." + name, "missing");
    return *it;
  }
};

/// A reader for the usual shape of a line, with no DOM: one object with
/// "id" (a string without escapes), "mu" and "contacts" (three objects with
/// "position", "normal" and optionally "mu"), numbers as JSON numbers or
/// strings without escapes, printable ASCII, and other root members (such as
/// the "certified" of `concur generate`) of any JSON value that skip_value
/// takes.  Anything else (unknown keys in a contact, repeated keys, escapes,
/// other bytes, any invalid value) makes it give up, and the full reader,
/// which names the field in its messages, reads the line instead: what this
/// one accepts, the full reader reads to the same grasp.
class plain_reader {
 public:
  plain_reader(std::string_view line, const read_options& opt) : s_(line), opt_(opt) {}

  /// Fills `g` (a blank grasp, see grasp_access, or one this reader filled
  /// before: every field is set anew) and the id's JSON text, or returns
  /// false, leaving `g` to be overwritten.
  bool read(grasp& g, std::string& id_json) {
    try {
      std::array<contact, 3>& contacts = detail::grasp_access::contacts(g);
      std::string_view id;
      bool has_id = false;
      std::array<std::string_view, 8> others;  // the other root keys, each once
      std::size_t n_others = 0;
      if (!object([&](std::string_view k) {
            if (k == "id") return !has_id && (has_id = plain_string(id));
            if (k == "mu") return !mu_seen_ && (mu_seen_ = number(detail::grasp_access::mu(g)));
            if (k == "contacts") return !contacts_seen_ && (contacts_seen_ = read_contacts(contacts));
            if (n_others == others.size() || std::find(others.begin(), others.begin() + n_others, k) != others.begin() + n_others)
              return false;
            others[n_others++] = k;
            return skip_value();
          }))
        return false;
      skip_space();
      if (p_ != s_.size() || !has_id || !mu_seen_ || !contacts_seen_) return false;
      detail::grasp_access::validate(g, true);  // may throw: the full reader says why
      id_json.assign(1, '"').append(id).push_back('"');
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }

 private:
  void skip_space() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\t' || s_[p_] == '\n' || s_[p_] == '\r')) ++p_;
  }
  bool eat(char c) {
    skip_space();
    if (p_ >= s_.size() || s_[p_] != c) return false;
    ++p_;
    return true;
  }
  /// A string of printable ASCII without escapes.
  bool plain_string(std::string_view& out) {
    if (!eat('"')) return false;
    const std::size_t b = p_;
    for (; p_ < s_.size() && s_[p_] != '"'; ++p_) {
      const auto c = static_cast<unsigned char>(s_[p_]);
      if (c < 0x20 || c >= 0x7f || c == '\\') return false;
    }
    if (p_ >= s_.size()) return false;
    out = s_.substr(b, p_++ - b);
    return true;
  }
  /// `{ key : value, ... }`, `member(key)` reading each value.
  template <class Member>
  bool object(Member&& member) {
    if (!eat('{')) return false;
    if (eat('}')) return true;
    do {
      std::string_view k;
      if (!plain_string(k) || !eat(':') || !member(k)) return false;
    } while (eat(','));
    return eat('}');
  }
  /// One JSON value (RFC 8259) of at most `deepest` nested arrays and
  /// objects, its strings printable ASCII without escapes, no key repeated
  /// in any of its objects (the full reader refuses repeated keys at any
  /// depth): read past, without recursion.  False for anything else, valid
  /// or not (the full reader then reads the line and names what is wrong).
  bool skip_value() {
    constexpr std::size_t deepest = 16, most_keys = 16;
    struct level {  // plain data: the stack is not initialised
      bool object;
      std::size_t keys;
      const char* key[most_keys];  // each key's text, key_size[k] long
      std::size_t key_size[most_keys];
    };
    std::array<level, deepest> open;
    std::size_t depth = 0;
    // An object's next key and its colon, unrepeated in that object.
    auto key = [&](level& l) {
      std::string_view k;
      if (l.keys == most_keys || !plain_string(k) || !eat(':')) return false;
      for (std::size_t j = 0; j < l.keys; ++j)
        if (std::string_view(l.key[j], l.key_size[j]) == k) return false;
      l.key[l.keys] = k.data();
      l.key_size[l.keys++] = k.size();
      return true;
    };
    for (;;) {
      // A value starts here.
      skip_space();
      if (p_ >= s_.size()) return false;
      const char c = s_[p_];
      bool done = true;  // a whole value read (else a container opened)
      if (c == '{' || c == '[') {
        if (depth == deepest) return false;
        ++p_;
        level& l = open[depth++];
        l.object = c == '{';
        l.keys = 0;
        if (eat(l.object ? '}' : ']')) --depth;  // empty
        else if (l.object && !key(l)) return false;
        else done = false;
      } else if (c == '"') {
        std::string_view t;
        if (!plain_string(t)) return false;
      } else if (c == '-' || (c >= '0' && c <= '9')) {
        const std::size_t len = detail::json_number_length(s_, p_);
        if (len == 0) return false;
        p_ += len;
      } else {
        bool literal = false;
        for (const std::string_view w : {"true", "false", "null"})
          if (s_.substr(p_, w.size()) == w) {
            p_ += w.size();
            literal = true;
            break;
          }
        if (!literal) return false;
      }
      if (!done) continue;
      // After a value: close what ends here, or go on to the next value.
      for (;;) {
        if (depth == 0) return true;
        level& l = open[depth - 1];
        if (eat(',')) {
          if (l.object && !key(l)) return false;
          break;
        }
        if (!eat(l.object ? '}' : ']')) return false;
        --depth;
      }
    }
  }
  bool number(rational& q) {
    skip_space();
    std::string_view text;
    if (p_ < s_.size() && s_[p_] == '"') {
      if (!plain_string(text)) return false;
    } else {
      const std::size_t len = detail::json_number_length(s_, p_);
      if (len == 0) return false;
      text = s_.substr(p_, len);
      p_ += len;
    }
    double d = 0;
    if (opt_.as_double && nearest_double_of(text, d)) {
      mpq_set_d(q.get_mpq_t(), d);  // exact
      return true;
    }
    detail::read_rational(text, "", q);  // throws on what it cannot read
    if (opt_.as_double) mpq_set_d(q.get_mpq_t(), nearest_double(q, ""));  // exact
    return true;
  }
  bool vector(vector_3& v) {
    return eat('[') && number(v[0]) && eat(',') && number(v[1]) && eat(',') && number(v[2]) && eat(']');
  }
  bool read_contacts(std::array<contact, 3>& cs) {
    if (!eat('[')) return false;
    for (std::size_t i = 0; i < 3; ++i) {
      if (i > 0 && !eat(',')) return false;
      bool position = false, normal = false, mu = false;
      contact& c = cs[i];
      if (!object([&](std::string_view k) {
            if (k == "position" && !position) return position = vector(c.position);
            if (k == "normal" && !normal) return normal = vector(c.inward_normal);
            if (k == "mu" && !mu) {
              if (!c.friction_coefficient) c.friction_coefficient.emplace();  // else its limbs are reused
              return mu = number(*c.friction_coefficient);
            }
            return false;
          }))
        return false;
      if (!position || !normal) return false;
      if (!mu) c.friction_coefficient.reset();  // a grasp used before may have had one
      c.edges.clear();                          // this reader leaves pyramids to the full one
    }
    return eat(']');
  }

  std::string_view s_;
  const read_options& opt_;
  std::size_t p_ = 0;
  bool mu_seen_ = false, contacts_seen_ = false;
};

}  // namespace

void detail::read_grasp(std::string_view line, const read_options& options, grasp& g, std::string& id) {
  id = "null";
  if (!plain_reader(line, options).read(g, id)) {
    const document doc = parse_json(line);
    if (!doc.id.empty()) id = doc.id;  // as written (docs/cli.md): never merged with another id, never lost
    g = reader{doc, options}.record();
  }
  if (options.outward_normals)  // exact; a valid grasp stays valid
    for (contact& c : detail::grasp_access::contacts(g)) {
      for (rational& x : c.inward_normal) mpq_neg(x.get_mpq_t(), x.get_mpq_t());
      for (vector_3& e : c.edges)  // in the normals' convention
        for (rational& x : e) mpq_neg(x.get_mpq_t(), x.get_mpq_t());
    }
}

record read_record(std::string_view line, const read_options& options) {
  record out;
  grasp g = detail::grasp_access::blank();
  try {
    detail::read_grasp(line, options, g, out.id);
    out.value = std::move(g);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  line.resize(detail::line_end(line, 0, line.size()));
  return true;
}

grasp parse_grasp(std::string_view line, const read_options& options) {
  grasp g = detail::grasp_access::blank();
  std::string id;
  detail::read_grasp(line, options, g, id);
  return g;
}

}  // namespace concur
