// The JSON Lines writer: the contract's output line, byte for byte what
// nlohmann's ordered_json::dump() gives, without building a tree.
#include "concur/io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>

#include "io_detail.hpp"

namespace concur {
namespace {

using ojson = nlohmann::ordered_json;

/// JSON text written straight into a string, byte for byte what
/// `ordered_json::dump()` gives for the same tree (the contract's format): no
/// intermediate tree, one buffer per line.
class json_text {
 public:
  explicit json_text(std::string& out) : out_(out) {}
  json_text& key(std::string_view k) {  // keys are this file's own ASCII names
    // The comma, the quoted key and the colon in one append (keys are short).
    std::array<char, 64> buf;
    if (k.size() + 4 > buf.size()) {
      comma();
      out_.append(1, '"').append(k).append("\":");
    } else {
      std::size_t n = 0;
      if (!fresh_) buf[n++] = ',';
      buf[n++] = '"';
      std::copy(k.begin(), k.end(), buf.begin() + static_cast<std::ptrdiff_t>(n));
      n += k.size();
      buf[n++] = '"';
      buf[n++] = ':';
      out_.append(buf.data(), n);
    }
    fresh_ = true;
    return *this;
  }
  void open(char c) {
    comma();
    out_ += c;
    fresh_ = true;
  }
  void close(char c) {
    out_ += c;
    fresh_ = false;
  }
  void null() { raw("null"); }
  void boolean(bool b) { raw(b ? "true" : "false"); }
  void integer(int v) {
    char buf[16];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    raw(std::string_view(buf, static_cast<std::size_t>(end - buf)));
  }
  void number(double x) {
    std::array<char, 65> buf;  // the comma, then the number: one append
    std::size_t n = 0;
    if (!fresh_) buf[n++] = ',';
    out_.append(buf.data(), static_cast<std::size_t>(put_number(buf.data() + n, x) - buf.data()));
    fresh_ = false;
  }
  void number(const std::optional<double>& x) { x ? number(*x) : null(); }
  void string(std::string_view s) {
    const bool plain = std::all_of(s.begin(), s.end(), [](char c) {
      return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x80 && c != '"' && c != '\\';
    });
    if (!plain) return raw(ojson(std::string(s)).dump());  // escapes and UTF-8 checks as dump() does them
    comma();
    out_ += '"';
    out_ += s;
    out_ += '"';
    fresh_ = false;
  }
  void point(const std::array<double, 3>& p) {
    // `[x,y,z]` (after its comma) in one append.
    std::array<char, 3 * 64 + 8> buf;
    char* at = buf.data();
    if (!fresh_) *at++ = ',';
    *at++ = '[';
    for (std::size_t d = 0; d < 3; ++d) {
      if (d > 0) *at++ = ',';
      at = put_number(at, p[d]);
    }
    *at++ = ']';
    out_.append(buf.data(), static_cast<std::size_t>(at - buf.data()));
    fresh_ = false;
  }
  /// A point whose coordinates beyond binary64 are given as decimals
  /// (empty strings: the double).
  void point(const std::array<double, 3>& p, const std::array<std::string, 3>& decimal) {
    open('[');
    for (int d = 0; d < 3; ++d) {
      if (!decimal[static_cast<std::size_t>(d)].empty()) string(decimal[static_cast<std::size_t>(d)]);
      else number(p[static_cast<std::size_t>(d)]);
    }
    close(']');
  }
  /// Already serialised JSON.
  void raw(std::string_view text) {
    comma();
    out_ += text;
    fresh_ = false;
  }

 private:
  void comma() {
    if (!fresh_) out_ += ',';
    fresh_ = false;
  }
  /// x as dump() writes it (NaN and infinities as null) at `at`, which has
  /// 64 bytes of room (a double needs at most 25); returns its end.
  static char* put_number(char* at, double x) {
    if (!std::isfinite(x)) return std::copy_n("null", 4, at);
    return nlohmann::detail::to_chars(at, at + 64, x);  // dump()'s own formatting
  }
  std::string& out_;
  bool fresh_ = true;  // nothing written yet at this level (or right after a key)
};

void write_polygon(json_text& o, const polygon_result& p) {
  o.open('{');
  o.key("kind").string(to_string(p.kind));
  o.key("bounded").boolean(p.bounded);
  o.key("area");
  if (!p.area_decimal.empty()) o.string(p.area_decimal);  // beyond binary64's normal range (docs/cli.md)
  else o.number(p.area);
  o.key("vertices").open('[');
  for (std::size_t k = 0; k < p.vertices.size(); ++k) {
    if (k < p.vertex_decimals.size()) o.point(p.vertices[k], p.vertex_decimals[k]);
    else o.point(p.vertices[k]);
  }
  o.close(']');
  o.close('}');
}

/// The judgment's fields, after whatever the caller has written into the
/// open object `o`.
void write_judgment(json_text& o, const judge_result& r) {
  o.key("exists").boolean(r.exists());
  o.key("sectors").open('[');
  for (const sector_info& s : r.sectors) {
    o.open('{');
    o.key("exists").boolean(s.exists);
    o.key("tangent").boolean(s.tangent);
    // An angle below binary64's normal range is its decimal (docs/cli.md).
    auto angle = [&](const char* key, const std::optional<double>& x, const std::string& decimal) {
      o.key(key);
      if (!decimal.empty()) o.string(decimal);
      else o.number(x);
    };
    angle("delta_deg", s.delta_deg, s.delta_decimal);
    angle("half_angle_deg", s.half_angle_deg, s.half_angle_decimal);
    if (s.pyramid_edges > 0) {  // additive, for pyramid contacts only
      o.key("model").string("pyramid");
      o.key("edges").integer(static_cast<int>(s.pyramid_edges));
      o.key("boundary");
      if (s.boundary) {
        o.open('[');
        for (const vector_3& b : *s.boundary) {
          o.open('[');
          for (const rational& x : b) o.string(to_string(x));
          o.close(']');
        }
        o.close(']');
      } else {
        o.null();
      }
      angle("cone_half_angle_deg", s.cone_half_angle_deg, s.cone_half_angle_decimal);
    }
    o.close('}');
  }
  o.close(']');
  o.key("criterion").open('{');
  o.key("verdict").boolean(r.criterion.verdict);
  o.key("failed_step");
  r.criterion.failed_step ? o.integer(*r.criterion.failed_step) : o.null();
  o.key("permutations").open('[');
  for (const permutation_result& p : r.criterion.permutations) {
    o.open('{');
    o.key("i").integer(p.i);
    o.key("j").integer(p.j);
    o.key("k").integer(p.k);
    o.key("inside").integer(p.inside);
    o.key("boundary").integer(p.boundary);
    o.key("outside").integer(p.outside);
    o.key("satisfied").boolean(p.satisfied);
    o.close('}');
  }
  o.close(']');
  o.close('}');
  o.key("polygon");
  write_polygon(o, r.polygons.concurrent);
  o.key("cross_check").open('{');
  o.key("agree").boolean(r.polygons.cross_check.agree);
  o.key("reason").string(r.polygons.cross_check.reason);
  o.close('}');
  o.key("equilibrium_polygon");
  write_polygon(o, r.polygons.equilibrium);
  o.key("force_closure").boolean(r.forces.force_closure);
  o.key("internal_force");
  if (const auto& w = r.forces.witness) {
    o.open('{');
    o.key("forces");
    if (w->forces_inside) {
      o.open('[');
      for (const auto& f : w->forces) o.point(f);
      o.close(']');
    } else {
      o.null();  // no double triple strictly inside the cones: not printed (docs/cli.md)
    }
    o.key("lines_meet").string(w->meet == lines_meet::point ? "point" : "parallel");
    o.key("point");
    w->point ? o.point(*w->point, w->point_decimal) : o.null();
    o.key("point_in_triangle");
    w->point_in_triangle ? o.boolean(*w->point_in_triangle) : o.null();
    if (!w->forces_inside)
      o.key("forces_note").string("no triple of doubles found strictly inside the cones (narrower than double "
                                  "resolution there); force closure itself is exact");
    o.close('}');
  } else {
    o.null();
  }
}

}  // namespace

std::string judgment_json(const judge_result& r) {
  std::string text;
  json_text o(text);
  o.open('{');
  write_judgment(o, r);
  o.close('}');
  return text;
}

void detail::append_judgment(std::string& out, std::string_view id, const judge_result& r) {
  json_text o(out);
  o.open('{');
  o.key("id").raw(id);
  write_judgment(o, r);
  o.close('}');
}

void detail::append_error(std::string& out, std::string_view id, const std::string& message) {
  out.append("{\"id\":").append(id).append(",\"error\":");
  out += ojson(message).dump(-1, ' ', false, ojson::error_handler_t::replace);
  out += '}';
}

}  // namespace concur
