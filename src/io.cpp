#include "concur/io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace concur {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

/// A DOM builder that rejects duplicate keys.
class strict_dom : public nlohmann::detail::json_sax_dom_parser<json> {
  using base = nlohmann::detail::json_sax_dom_parser<json>;
  std::vector<std::vector<std::string>> keys_;

 public:
  explicit strict_dom(json& root) : base(root, true) {}
  bool start_object(std::size_t n) {
    keys_.emplace_back();
    return base::start_object(n);
  }
  bool end_object() {
    keys_.pop_back();
    return base::end_object();
  }
  bool key(std::string& k) {
    auto& seen = keys_.back();
    if (std::find(seen.begin(), seen.end(), k) != seen.end())
      throw std::invalid_argument("invalid JSON: duplicate key \"" + k + "\"");
    seen.push_back(k);
    return base::key(k);
  }
};

bool digit(char c) { return c >= '0' && c <= '9'; }

/// Length of the JSON number (RFC 8259 grammar) starting at s[p], or 0.
std::size_t json_number_length(std::string_view s, std::size_t p) {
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

/// A parsed record whose numbers are kept as their text: every JSON number
/// in `dom` is an index into `numbers`, so that 0.1 can be read as 1/10 and
/// 1e400 is not lost to double overflow.
struct document {
  json dom;
  std::vector<std::string> numbers;
};

document parse_json(std::string_view line) {
  document doc;
  std::string text;
  text.reserve(line.size());
  for (std::size_t p = 0; p < line.size();) {
    const char c = line[p];
    if (c == '"') {  // copy a string verbatim, escapes included
      const std::size_t b = p++;
      while (p < line.size() && line[p] != '"') p += line[p] == '\\' ? 2 : 1;
      p = std::min(p + 1, line.size());
      text.append(line.substr(b, p - b));
    } else if (c == '-' || digit(c)) {
      const std::size_t len = json_number_length(line, p);
      if (len == 0) {
        std::size_t e = p + 1;
        while (e < line.size() && (digit(line[e]) || std::string_view(".eE+-").find(line[e]) != std::string_view::npos)) ++e;
        throw std::invalid_argument("invalid JSON: malformed number '" + std::string(line.substr(p, std::min<std::size_t>(e - p, 64))) + "'");
      }
      // Spaces keep adjacent tokens apart ("01" must stay two tokens, an error).
      text += ' ' + std::to_string(doc.numbers.size()) + ' ';
      doc.numbers.emplace_back(line.substr(p, len));
      p += len;
    } else {
      text += c;
      ++p;
    }
  }
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument("invalid JSON: empty line, expected a grasp object");
  strict_dom dom(doc.dom);
  try {
    json::sax_parse(text, &dom);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto q = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    throw std::invalid_argument("invalid JSON: " + (q == std::string::npos ? what : what.substr(q + 2)));
  }
  return doc;
}

/// Reads the values of a document.
struct reader {
  const document& doc;
  const read_options& opt;

  const std::string& text_of(const json& number) const { return doc.numbers.at(number.get<std::size_t>()); }

  /// The value as it was written (numbers by their text), shortened.
  std::string render(const json& v) const {
    std::string s;
    if (v.is_number()) s = text_of(v);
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

  /// The value for echoing (the id): numbers parsed as JSON numbers.
  ojson echo(const json& v) const {
    if (v.is_number()) {
      try {
        return ojson::parse(text_of(v));
      } catch (const ojson::exception&) {
        return ojson(std::strtod(text_of(v).c_str(), nullptr));  // beyond binary64: null
      }
    }
    if (v.is_array()) {
      ojson a = ojson::array();
      for (const auto& x : v) a.push_back(echo(x));
      return a;
    }
    if (v.is_object()) {
      ojson o = ojson::object();
      for (auto it = v.begin(); it != v.end(); ++it) o[it.key()] = echo(it.value());
      return o;
    }
    return ojson::parse(v.dump());
  }

  rational number(const json& v, const std::string& field) const {
    rational q;
    if (v.is_number()) q = parse_rational(text_of(v), field);
    else if (v.is_string()) q = parse_rational(v.get_ref<const std::string&>(), field);
    else fail(field, "expected a number or a string holding one, got " + render(v));
    if (opt.as_double) q = rational(nearest_double(q, field));
    return q;
  }

  vector_3 vector(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected an array of 3 numbers, got " + render(v));
    vector_3 r;
    for (std::size_t d = 0; d < 3; ++d) r[d] = number(v[d], field + "[" + std::to_string(d) + "]");
    return r;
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

ojson polygon_json(const polygon_result& p) {
  ojson o = ojson::object();
  o["kind"] = to_string(p.kind);
  o["bounded"] = p.bounded;
  o["area"] = p.area ? ojson(*p.area) : ojson(nullptr);
  o["vertices"] = p.vertices;
  return o;
}

void fill(ojson& out, const judge_result& r) {
  out["exists"] = r.exists();
  ojson sectors = ojson::array();
  for (const sector_info& s : r.sectors) {
    ojson o = ojson::object();
    o["exists"] = s.exists;
    o["tangent"] = s.tangent;
    o["delta_deg"] = s.delta_deg;
    o["half_angle_deg"] = s.half_angle_deg ? ojson(*s.half_angle_deg) : ojson(nullptr);
    sectors.push_back(std::move(o));
  }
  out["sectors"] = std::move(sectors);
  ojson crit = ojson::object();
  crit["verdict"] = r.criterion.verdict;
  crit["failed_step"] = r.criterion.failed_step ? ojson(*r.criterion.failed_step) : ojson(nullptr);
  ojson perms = ojson::array();
  for (const permutation_result& p : r.criterion.permutations) {
    ojson o = ojson::object();
    o["i"] = p.i;
    o["j"] = p.j;
    o["k"] = p.k;
    o["inside"] = p.inside;
    o["boundary"] = p.boundary;
    o["outside"] = p.outside;
    o["satisfied"] = p.satisfied;
    perms.push_back(std::move(o));
  }
  crit["permutations"] = std::move(perms);
  out["criterion"] = std::move(crit);
  out["polygon"] = polygon_json(r.polygons.concurrent);
  out["cross_check"] = {{"agree", r.polygons.cross_check.agree}, {"reason", r.polygons.cross_check.reason}};
  out["equilibrium_polygon"] = polygon_json(r.polygons.equilibrium);
  out["force_closure"] = r.forces.force_closure;
  if (const auto& w = r.forces.witness) {
    ojson wj = ojson::object();
    wj["forces"] = w->forces;
    wj["lines_meet"] = w->meet == lines_meet::point ? "point" : "parallel";
    wj["point"] = w->point ? ojson(*w->point) : ojson(nullptr);
    wj["point_in_triangle"] = w->point_in_triangle ? ojson(*w->point_in_triangle) : ojson(nullptr);
    out["internal_force"] = std::move(wj);
  } else {
    out["internal_force"] = nullptr;
  }
}

}  // namespace

record read_record(std::string_view line, const read_options& options) {
  record out;
  out.id = "null";
  try {
    const document doc = parse_json(line);
    const reader rd{doc, options};
    if (doc.dom.is_object())
      if (auto it = doc.dom.find("id"); it != doc.dom.end()) out.id = rd.echo(*it).dump();
    out.value = rd.record();
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

std::string judgment_json(const judge_result& r) {
  ojson out = ojson::object();
  fill(out, r);
  return out.dump();
}

grasp parse_grasp(std::string_view line, const read_options& options) {
  const document doc = parse_json(line);
  return reader{doc, options}.record();
}

float_reference::grasp to_doubles(const grasp& g) {
  float_reference::grasp f;
  for (int i = 0; i < 3; ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    for (int d = 0; d < 3; ++d) {
      f.position[i][d] = nearest_double(g[i].position[d], at + ".position[" + std::to_string(d) + "]");
      f.inward_normal[i][d] = nearest_double(g[i].inward_normal[d], at + ".normal[" + std::to_string(d) + "]");
    }
    if (g[i].friction_coefficient) f.contact_mu[i] = nearest_double(*g[i].friction_coefficient, at + ".mu");
  }
  f.mu = nearest_double(g.friction_coefficient(), "mu");
  return f;
}

judge_result as_judgment(const float_reference::result& f) {
  judge_result r;
  for (int i = 0; i < 3; ++i) {
    r.sectors[i].exists = f.sectors[i].exists;
    r.sectors[i].delta_deg = f.sectors[i].delta_deg;
    if (f.sectors[i].exists) r.sectors[i].half_angle_deg = f.sectors[i].half_angle_deg;
  }
  r.criterion.verdict = f.verdict;
  if (f.failed_step) r.criterion.failed_step = f.failed_step;
  for (const auto& p : f.permutations) {
    permutation_result q;
    q.i = p.i;
    q.j = p.j;
    q.k = p.k;
    q.inside = p.inside;
    q.boundary = p.boundary;
    q.outside = p.outside;
    q.satisfied = p.satisfied;
    r.criterion.permutations.push_back(q);
  }
  auto region = [](const float_reference::region& g) {
    polygon_result p;
    p.kind = g.kind;
    p.bounded = g.bounded;
    p.area = g.area;
    p.vertices = g.vertices;
    return p;
  };
  r.polygons.concurrent = region(f.polygon);
  r.polygons.equilibrium = region(f.equilibrium);
  r.polygons.cross_check.agree = f.verdict == (f.polygon.kind == polygon_kind::polygon);
  r.polygons.cross_check.reason = "float reference: criterion and float polygon compared with tolerance";
  r.forces.force_closure = f.force_closure;
  if (f.forces) {
    internal_force_witness w;
    w.forces = *f.forces;
    r.forces.witness = w;
  }
  return r;
}

std::string judge_line(std::string_view line, const read_options& options, bool& failed) {
  judge_options o;
  o.read = options;
  return judge_line(line, o, failed);
}

std::string judge_line(std::string_view line, const judge_options& options, bool& failed) {
  ojson id = nullptr;
  try {
    const document doc = parse_json(line);
    const reader rd{doc, options.read};
    if (doc.dom.is_object())
      if (auto it = doc.dom.find("id"); it != doc.dom.end()) id = rd.echo(*it);
    const grasp g = rd.record();
    ojson out = ojson::object();
    out["id"] = id;
    if (options.engine == engine::exact) fill(out, judge(g, options.settings));
    else fill(out, as_judgment(float_reference::judge(to_doubles(g), options.float_options)));
    failed = false;
    return out.dump();
  } catch (const std::exception& e) {
    // Bad input is std::invalid_argument; anything else (e.g. bad_alloc on a
    // huge exact number) still yields an error line: nothing is dropped.
    ojson out = ojson::object();
    out["id"] = id;
    out["error"] = dynamic_cast<const std::invalid_argument*>(&e) ? std::string(e.what())
                                                                  : std::string("internal error: ") + e.what();
    failed = true;
    return out.dump(-1, ' ', false, ojson::error_handler_t::replace);
  }
}

std::size_t judge_stream(std::istream& in, std::ostream& out, const read_options& options) {
  judge_options o;
  o.read = options;
  return judge_stream(in, out, o);
}

std::size_t judge_stream(std::istream& in, std::ostream& out, const judge_options& options) {
  // Blocks of lines, pipelined: while `threads` workers judge block k (taking
  // lines from a shared counter), this thread writes block k-1 and reads block
  // k+1.  Output order is input order; memory is three blocks.
  const unsigned threads = std::max(1u, options.threads);
  const std::size_t block = 2048 * threads;
  struct batch {
    std::vector<std::string> lines, results;
    std::vector<char> failed;
  };
  batch cur, prev, next;
  std::size_t failures = 0, done = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  bool more = true;
  auto read = [&](batch& b) {
    b.lines.clear();
    std::string line;
    while (b.lines.size() < block && (more = static_cast<bool>(std::getline(in, line)))) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      b.lines.push_back(std::move(line));
    }
  };
  auto write = [&](batch& b) {
    for (std::size_t k = 0; k < b.results.size(); ++k) {
      out << b.results[k] << '\n';
      failures += static_cast<std::size_t>(b.failed[k]);
    }
    done += b.results.size();
    b.results.clear();
    if (options.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::milliseconds(500)) {
        last_report = now;
        const double secs = std::chrono::duration<double>(now - start).count();
        std::fprintf(stderr, "\rconcur: %zu lines, %.0f lines/s", done, secs > 0 ? static_cast<double>(done) / secs : 0.0);
        std::fflush(stderr);
      }
    }
  };
  read(cur);
  while (!cur.lines.empty()) {
    cur.results.assign(cur.lines.size(), std::string());
    cur.failed.assign(cur.lines.size(), 0);
    std::atomic<std::size_t> next_line{0};
    auto work = [&] {
      for (std::size_t k; (k = next_line.fetch_add(16)) < cur.lines.size();)
        for (std::size_t e = std::min(k + 16, cur.lines.size()); k < e; ++k) {
          bool f = false;
          cur.results[k] = judge_line(cur.lines[k], options, f);
          cur.failed[k] = f;
        }
    };
    if (threads == 1) {
      work();
      write(cur);
      if (more) read(next);
      else next.lines.clear();
    } else {
      std::vector<std::thread> pool;
      for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
      write(prev);  // overlapped with the workers
      if (more) read(next);
      else next.lines.clear();
      for (auto& th : pool) th.join();
      std::swap(prev, cur);
    }
    std::swap(cur, next);
  }
  write(prev);
  if (options.progress && done > 0) std::fprintf(stderr, "\rconcur: %zu lines\n", done);
  out.flush();
  return failures;
}

}  // namespace concur
