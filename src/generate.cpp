// concur generate: reproducible certified test grasps of every kind.
#include "concur/generate.hpp"

#include <charconv>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <random>

#include "concur/critical_friction.hpp"
#include "concur/io.hpp"

namespace concur {
namespace {

using m3 = std::array<std::array<rational, 3>, 3>;

rational q(long p, long d = 1) {
  rational r(p, d);
  r.canonicalize();
  return r;
}

/// Uniform integer in [lo, hi] from raw 32-bit draws (the same on every
/// standard library, unlike std::uniform_int_distribution).
long draw(std::mt19937& rng, long lo, long hi) { return lo + static_cast<long>(rng() % static_cast<unsigned long>(hi - lo + 1)); }

m3 rotation(std::mt19937& rng) {
  static const long triples[5][3] = {{3, 4, 5}, {5, 12, 13}, {8, 15, 17}, {7, 24, 25}, {20, 21, 29}};
  m3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = i == j ? 1 : 0;
  for (int axis = 0; axis < 3; ++axis) {
    const long* t = triples[draw(rng, 0, 4)];
    const rational c = q(t[0], t[2]), s = q(draw(rng, 0, 1) ? t[1] : -t[1], t[2]);
    m3 a;
    for (auto& row : a) row = {0, 0, 0};
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    a[axis][axis] = 1;
    a[u][u] = c;
    a[u][v] = -s;
    a[v][u] = s;
    a[v][v] = c;
    m3 b;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        b[i][j] = 0;
        for (int k = 0; k < 3; ++k) b[i][j] += a[i][k] * r[k][j];
      }
    r = b;
  }
  return r;
}

vector_3 rotate(const m3& m, const vector_3& x) {
  vector_3 y;
  for (int i = 0; i < 3; ++i) y[i] = m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2];
  return y;
}

/// Moves a planar construction into a random rational pose in space.
grasp place(std::mt19937& rng, std::array<contact, 3> cs, const rational& mu) {
  const m3 r = rotation(rng);
  const vector_3 shift = {q(draw(rng, -40, 40), 8), q(draw(rng, -40, 40), 8), q(draw(rng, -40, 40), 8)};
  for (auto& c : cs) {
    c.position = rotate(r, c.position);
    for (int d = 0; d < 3; ++d) c.position[d] += shift[d];
    c.inward_normal = rotate(r, c.inward_normal);
  }
  return grasp(cs, mu);
}

contact planar(rational x, rational y, rational nx, rational ny, std::optional<rational> mu = std::nullopt) {
  return contact{{x, y, 0}, {nx, ny, 0}, mu};
}

grasp random_grasp(std::mt19937& rng) {
  for (;;) {
    std::array<contact, 3> cs;
    for (auto& c : cs) c.position = {q(draw(rng, -32, 32), 8), q(draw(rng, -32, 32), 8), q(draw(rng, -8, 8), 8)};
    vector_3 g = {0, 0, 0};
    for (const auto& c : cs)
      for (int d = 0; d < 3; ++d) g[d] += c.position[d] / 3;
    for (auto& c : cs)
      for (int d = 0; d < 3; ++d) c.inward_normal[d] = g[d] - c.position[d] + q(draw(rng, -4, 4), 16);
    try {
      return grasp(cs, q(draw(rng, 2, 16), 16));
    } catch (const std::invalid_argument&) {  // collinear or a zero normal: draw again
    }
  }
}

/// The exactly degenerate constructions, all with rational boundary directions
/// in their plane (z = 0, in-plane normals, Pythagorean mu) before placing.
grasp degenerate_grasp(std::mt19937& rng, int variant) {
  const rational a = q(draw(rng, 1, 6), 2), b = q(draw(rng, 1, 6), 2), c = q(draw(rng, 1, 6), 2);
  switch (variant) {
    case 0: {
      // S1 = {x, y >= 0}, S2 = {x <= w, y >= 0}: P_12 = {C1, C2}, and S3's
      // boundary ray along (1,-1) from C3 = (w - b, b) passes exactly through C2.
      const rational w = a + b;
      return place(rng, {planar(0, 0, 1, 1), planar(w, 0, -1, 1), planar(w - b, b + 0 * c, 0, -1)}, q(1));
    }
    case 1:  // T is the single point (0,0)
      return place(rng, {planar(0, 0, 1, 1), planar(0, -a, -1, 1), planar(b, 0, -1, -1)}, q(1));
    case 2:  // T is the segment (0,0)-(0,c)
      return place(rng, {planar(0, 0, 1, 1), planar(0, -a, -1, 1), planar(b, c, -1, -1)}, q(1));
    case 3: {
      // The 3-4-5 grasp scaled: every point of every P_ij on a boundary.
      const rational s = a;
      return place(rng, {planar(0, 0, 2, 1), planar(6 * s, 0, -2, 1), planar(3 * s, 4 * s, 0, -1, q(3, 4))}, q(1, 2));
    }
    default: {
      // A tangent sector: in-plane part 4 (3/5, 4/5), out of plane 3, mu = 3/4.
      return place(rng,
                   {contact{{0, 0, 0}, {q(12, 5), q(16, 5), 3}, q(3, 4)}, planar(4 * a, 0, -1, 1),
                    planar(2 * a, 4 * b, 0, -1)},
                   q(1));
    }
  }
}

/// A grasp whose exact critical coefficient is the rational `mu_star` by
/// construction (the closed forms of docs/critical-friction.md); mu = 1.
grasp tie_construction(std::mt19937& rng, rational& mu_star) {
  // Directions from the contacts to the origin, positively spanning the
  // plane (6/5 u1 + u2 + u3 = 0), each of length 1 with rational components.
  const rational u[3][2] = {{q(1), q(0)}, {q(-3, 5), q(4, 5)}, {q(-3, 5), q(-4, 5)}};
  rational len[3];
  for (auto& l : len) l = q(draw(rng, 2, 12), 2);
  switch (draw(rng, 0, 2)) {
    case 0: {
      // Normals towards the origin tilted out of the plane by tan t_i:
      // mu* = max t_i (the last sector to appear; then the forces towards
      // the origin balance strictly inside).
      std::array<contact, 3> cs;
      mu_star = 0;
      for (int i = 0; i < 3; ++i) {
        const rational t = q(draw(rng, 1, 15), 16);
        mu_star = std::max(mu_star, t);
        cs[static_cast<std::size_t>(i)] =
            contact{{-len[i] * u[i][0], -len[i] * u[i][1], 0}, {5 * u[i][0], 5 * u[i][1], 5 * t}, std::nullopt};
      }
      return place(rng, cs, q(1));
    }
    case 1: {
      // A two-finger pinch: fingers at (0,0) and (w,0) with normals (1, -t)
      // and (-1, -t), a third pushing down at (x, h).  Below mu = t every
      // admissible force points downwards; at t the pinch along e12 appears:
      // mu* = |e12 x n1| / (e12 . n1) = t.
      const rational t = q(draw(rng, 1, 15), 16), w = len[0] + len[1];
      mu_star = t;
      return place(rng, {planar(0, 0, 1, -t), planar(w, 0, -1, -t), planar(q(draw(rng, 1, 9), 10) * w, len[2], 0, -1)},
                   q(1));
    }
    default: {
      // Normals towards the origin rotated by theta, tan theta rational: below
      // tan theta every admissible force turns the same way about the origin,
      // above it the forces towards the origin balance: mu* = tan theta.
      static const long triples[5][3] = {{4, 3, 5}, {12, 5, 13}, {15, 8, 17}, {24, 7, 25}, {21, 20, 29}};
      const long* tr = triples[draw(rng, 0, 4)];
      const rational c = q(tr[0], tr[2]), sn = q(draw(rng, 0, 1) ? tr[1] : -tr[1], tr[2]);
      mu_star = q(tr[1], tr[0]);
      std::array<contact, 3> cs;
      for (int i = 0; i < 3; ++i)
        cs[static_cast<std::size_t>(i)] = planar(-len[i] * u[i][0], -len[i] * u[i][1], c * u[i][0] - sn * u[i][1],
                                                 sn * u[i][0] + c * u[i][1]);
      return place(rng, cs, q(1));
    }
  }
}

grasp tie_grasp(std::mt19937& rng) {
  for (;;) {
    rational expected;
    const grasp g = tie_construction(rng, expected);
    const critical_value v = critical_mu(g).force_closure;
    // The exact computation must find the closed form; a construction it
    // does not confirm is drawn again (never seen), so that every line is a tie.
    if (v.mu && *v.mu == expected) return grasp(g.contacts(), expected);
  }
}

}  // namespace

generator::generator(generate_kind kind, std::uint32_t seed) : kind_(kind), rng_(seed) {}

grasp generator::next() {
  std::mt19937& rng = rng_;
  switch (kind_) {
    case generate_kind::random: return random_grasp(rng);
    case generate_kind::degenerate: return degenerate_grasp(rng, static_cast<int>(draw(rng, 0, 4)));
    case generate_kind::tangent: return degenerate_grasp(rng, 4);
    case generate_kind::fc_tie: return tie_grasp(rng);
    case generate_kind::near: {
      // Every position coordinate and normal component moved by -1, 0 or +1
      // times 1e-14 of its magnitude: each exact coincidence is broken, by
      // far less than a double can see around it.
      grasp g = degenerate_grasp(rng, static_cast<int>(draw(rng, 0, 4)));
      std::array<contact, 3> cs = g.contacts();
      mpz_class ten14;
      mpz_ui_pow_ui(ten14.get_mpz_t(), 10, 14);
      auto nudge = [&](rational& x) {
        const rational scale = sgn(x) == 0 ? rational(1) : rational(abs(x));
        x += rational(draw(rng, -1, 1)) * scale / rational(ten14);
      };
      for (auto& c : cs) {
        for (auto& x : c.position) nudge(x);
        for (auto& x : c.inward_normal) nudge(x);
      }
      try {
        return grasp(cs, g.friction_coefficient());
      } catch (const std::invalid_argument&) {
        return g;  // cannot happen for these constructions; keep N out
      }
    }
  }
  return random_grasp(rng);  // not reached: every kind returns above
}

std::vector<grasp> generate(generate_kind kind, std::size_t count, std::uint32_t seed) {
  generator gen(kind, seed);
  std::vector<grasp> out;
  out.reserve(count);
  for (std::size_t n = 0; n < count; ++n) out.push_back(gen.next());
  return out;
}

std::string certified_record(const std::string& id, const grasp& g, bool outward_normals) {
  using ojson = nlohmann::ordered_json;
  ojson o = ojson::object();
  o["id"] = id;
  o["mu"] = to_string(g.friction_coefficient());
  ojson cs = ojson::array();
  for (const contact& c : g.contacts()) {
    ojson j = ojson::object();
    j["position"] = {to_string(c.position[0]), to_string(c.position[1]), to_string(c.position[2])};
    const rational sense = outward_normals ? -1 : 1;
    j["normal"] = {to_string(sense * c.inward_normal[0]), to_string(sense * c.inward_normal[1]),
                   to_string(sense * c.inward_normal[2])};
    if (c.friction_coefficient) j["mu"] = to_string(*c.friction_coefficient);
    if (!c.edges.empty()) {
      ojson es = ojson::array();
      for (const vector_3& e : c.edges)
        es.push_back({to_string(sense * e[0]), to_string(sense * e[1]), to_string(sense * e[2])});
      j["edges"] = es;
    }
    cs.push_back(j);
  }
  o["contacts"] = cs;
  o["certified"] = ojson::parse(judgment_json(judge(g)));
  return o.dump();
}

grasp rounded_to_doubles(const grasp& g) {
  std::array<contact, 3> cs = g.contacts();
  for (int i = 0; i < 3; ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    contact& c = cs[static_cast<std::size_t>(i)];
    for (int d = 0; d < 3; ++d) {
      c.position[d] = rational(nearest_double(c.position[d], at + ".position[" + std::to_string(d) + "]"));
      c.inward_normal[d] = rational(nearest_double(c.inward_normal[d], at + ".normal[" + std::to_string(d) + "]"));
    }
    if (c.friction_coefficient) c.friction_coefficient = rational(nearest_double(*c.friction_coefficient, at + ".mu"));
    for (std::size_t j = 0; j < c.edges.size(); ++j)
      for (int d = 0; d < 3; ++d)
        c.edges[j][d] = rational(nearest_double(c.edges[j][d], at + ".edges[" + std::to_string(j) + "][" + std::to_string(d) + "]"));
  }
  return grasp(std::move(cs), rational(nearest_double(g.friction_coefficient(), "mu")));
}

namespace {

/// Whether x is a binary64 value exactly (false for one beyond binary64's
/// range, such as 1e400: nearest_double would throw there).
bool is_double(const rational& x) {
  if (mpz_popcount(x.get_den_mpz_t()) != 1) return false;  // not a dyadic rational (0.1, 1/3)
  try {
    return rational(nearest_double(x, "")) == x;
  } catch (const std::invalid_argument&) {
    return false;  // overflows binary64
  }
}

/// The shortest decimal that reads back as x, a binary64 value.
std::string shortest(const rational& x, const std::string& field) {
  if (!is_double(x)) throw std::invalid_argument(field + ": " + to_string(x) + " is not a binary64 value");
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, nearest_double(x, field));
  return std::string(buf, r.ptr);
}

}  // namespace

bool holds_only_doubles(const grasp& g) {
  if (!is_double(g.friction_coefficient())) return false;
  for (const contact& c : g.contacts()) {
    for (int d = 0; d < 3; ++d)
      if (!is_double(c.position[d]) || !is_double(c.inward_normal[d])) return false;
    if (c.friction_coefficient && !is_double(*c.friction_coefficient)) return false;
    for (const vector_3& e : c.edges)
      for (const rational& x : e)
        if (!is_double(x)) return false;
  }
  return true;
}

grasp with_pyramids(const grasp& g, std::size_t m) {
  if (m < 3 || m > max_pyramid_edges)
    throw std::invalid_argument("pyramid: 3 to " + std::to_string(max_pyramid_edges) + " edges, got " + std::to_string(m));
  constexpr double two_pi = 6.28318530717958647692;
  std::array<contact, 3> cs = g.contacts();
  for (int i = 0; i < 3; ++i) {
    contact& c = cs[static_cast<std::size_t>(i)];
    std::array<double, 3> n;
    for (int d = 0; d < 3; ++d) n[d] = c.inward_normal[d].get_d();
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& x : n) x /= len;
    // a: n x (the axis n is least along), b = n x a.
    int least = 0;
    for (int d = 1; d < 3; ++d)
      if (std::fabs(n[d]) < std::fabs(n[least])) least = d;
    std::array<double, 3> axis = {0, 0, 0};
    axis[least] = 1;
    auto cross = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
      return std::array<double, 3>{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
    };
    std::array<double, 3> a = cross(n, axis);
    const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (double& x : a) x /= la;
    const std::array<double, 3> b = cross(n, a);
    const double mu = std::min(g.friction_coefficient(i).get_d(), 1e6);
    c.edges.clear();
    for (std::size_t j = 0; j < m; ++j) {
      const double t = two_pi * static_cast<double>(j) / static_cast<double>(m);
      const double ct = std::cos(t), st = std::sin(t);
      vector_3 e;
      for (int d = 0; d < 3; ++d) e[d] = rational(n[d] + mu * (ct * a[d] + st * b[d]));
      c.edges.push_back(e);
    }
  }
  return grasp(std::move(cs), g.friction_coefficient());
}

std::string certified_double_record(const std::string& id, const grasp& g, bool outward_normals) {
  using ojson = nlohmann::ordered_json;
  std::string o = "{\"id\":" + ojson(id).dump() + ",\"mu\":" + shortest(g.friction_coefficient(), "mu") + ",\"contacts\":[";
  for (int i = 0; i < 3; ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    const contact& c = g[i];
    auto vec = [&](const vector_3& v, const std::string& field) {
      return "[" + shortest(v[0], field + "[0]") + "," + shortest(v[1], field + "[1]") + "," +
             shortest(v[2], field + "[2]") + "]";
    };
    const rational sense = outward_normals ? -1 : 1;
    const vector_3 normal = {sense * c.inward_normal[0], sense * c.inward_normal[1], sense * c.inward_normal[2]};
    o += std::string(i ? "," : "") + "{\"position\":" + vec(c.position, at + ".position") +
         ",\"normal\":" + vec(normal, at + ".normal");
    if (c.friction_coefficient) o += ",\"mu\":" + shortest(*c.friction_coefficient, at + ".mu");
    if (!c.edges.empty()) {
      o += ",\"edges\":[";
      for (std::size_t j = 0; j < c.edges.size(); ++j) {
        const vector_3& e = c.edges[j];
        o += std::string(j ? "," : "") + vec({sense * e[0], sense * e[1], sense * e[2]}, at + ".edges[" + std::to_string(j) + "]");
      }
      o += "]";
    }
    o += "}";
  }
  o += "],\"certified\":" + judgment_json(judge(g)) + "}";
  return o;
}

}  // namespace concur
