// The cross-check's sentence (docs/polygon.md): built without streams, it
// runs for every judged grasp.
#include "explain.hpp"

#include <string>
#include <type_traits>

namespace concur::detail {
namespace {

/// Writes a line's name (L1-, L2+, edge C1C2) at `out`, returns its end: no
/// string operations, this runs for every judged grasp.
char* line_name(char* out, const hp_line& l) {
  const char c = static_cast<char>('1' + l.apex);
  if (l.kind == hp_line::edge) {
    for (const char* p = "edge C"; *p; ++p) *out++ = *p;
    *out++ = c;
    *out++ = 'C';
    *out++ = static_cast<char>('1' + (l.apex + 1) % 3);
    return out;
  }
  *out++ = 'L';
  *out++ = c;
  *out++ = l.kind == hp_line::sector_minus ? '-' : '+';
  return out;
}

void append_vertex_name(std::string& s, const vertex& v) {
  char buf[32];  // "edge C1C2 x edge C2C3" is the longest
  char* end = buf;
  if (v.apex >= 0) {
    for (const char* p = "apex C"; *p; ++p) *end++ = *p;
    *end++ = static_cast<char>('1' + v.apex);
  } else {
    end = line_name(end, v.a);
    for (const char* p = " x "; *p; ++p) *end++ = *p;
    end = line_name(end, v.b);
  }
  s.append(buf, static_cast<std::size_t>(end - buf));
}

/// A string built with <<, without a stream's locale machinery (this runs
/// for every judged grasp).
struct text {
  std::string s;
  text& operator<<(const std::string& x) {
    s += x;
    return *this;
  }
  text& operator<<(const char* x) {
    s += x;
    return *this;
  }
  text& operator<<(char x) {
    s += x;
    return *this;
  }
  template <class I, class = std::enable_if_t<std::is_integral_v<I>>>
  text& operator<<(I x) {
    if (x >= 0 && x < 10) s += static_cast<char>('0' + x);
    else s += std::to_string(x);
    return *this;
  }
};

}  // namespace

cross_check_result explain(const criterion_result& crit, const region& t, const prepared& pr) {
  cross_check_result cc;
  const bool exists = t.kind == polygon_kind::polygon;
  cc.agree = crit.verdict == exists;
  text os;
  if (crit.failed_step == 1) {
    os << "a sector is missing (";
    bool first = true;
    for (int i = 0; i < 3; ++i)
      if (!pr.sector(i).exists) {
        os << (first ? "" : ", ") << "S" << i + 1 << (pr.sector(i).tangent ? " tangent" : " absent");
        first = false;
      }
    os << "): the criterion fails at Step 1 and the polygon is empty";
    cc.reason = os.s;
    return cc;
  }
  std::string vertices;
  vertices.reserve(24 * t.vertices.size());
  for (const vertex& v : t.vertices) {
    if (!vertices.empty()) vertices += ", ";
    append_vertex_name(vertices, v);
  }
  os.s.reserve(160 + vertices.size());
  if (crit.verdict) {
    if (exists)
      os << "criterion TRUE and the polygon is 2-dimensional (" << (t.bounded ? "bounded" : "unbounded")
         << ", vertices " << vertices << ")";
    else
      os << "criterion TRUE but the polygon is " << to_string(t.kind)
         << ": the criterion's soundness is violated (please report this grasp)";
    cc.reason = os.s;
    return cc;
  }
  const permutation_result* failed = nullptr;
  for (const auto& p : crit.permutations)
    if (!p.satisfied) {
      failed = &p;
      break;
    }
  os << "criterion FALSE at (" << failed->i << "," << failed->j << "," << failed->k << "): no point of P_" << failed->i
     << failed->j << " strictly inside S" << failed->k << " and " << failed->boundary << " on its boundary";
  if (!exists) {
    os << "; the polygon is " << to_string(t.kind);
    if (!t.vertices.empty()) os << " (vertices " << vertices << ")";
    cc.reason = os.s;
    return cc;
  }
  // Disagreement: the polygon exists.  Say which vertices the permutation saw.
  const int i = failed->i - 1, j = failed->j - 1;
  int from_pair = 0, apexes = 0;
  for (const vertex& v : t.vertices) {
    const int sa = v.a.apex, sb = v.b.apex;
    if (v.apex >= 0) ++apexes;
    else if ((sa == i && sb == j) || (sa == j && sb == i)) ++from_pair;
  }
  os << ", yet the polygon is 2-dimensional (" << (t.bounded ? "bounded" : "unbounded") << ", vertices " << vertices
     << "): ";
  if (from_pair == 0)
    os << "none of its vertices is a crossing of the boundaries of S" << i + 1 << " and S" << j + 1
       << ", so the points P_" << i + 1 << j + 1 << " the criterion inspects are not vertices of it";
  else
    os << from_pair << " of its vertices are crossings of S" << i + 1 << " and S" << j + 1 << " lying on the boundary of S"
       << failed->k << ", which the criterion counts as boundary points, not inside";
  if (apexes > 0) os << "; " << apexes << " vertex" << (apexes > 1 ? "es are apexes" : " is an apex");
  cc.reason = os.s;
  return cc;
}


}  // namespace concur::detail
