#pragma once
// Shared helpers for the tests: grasp builders, seeded random grasps, the
// predicates' expression shapes and the rounding modes.

#include <concur/grasp.hpp>

#include <array>
#include <cfenv>
#include <functional>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace concur::test {

/// The four rounding modes a caller may be in.
constexpr int rounding_modes[] = {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO};

/// The expression shapes of the library's predicates, over any number type
/// (the filter's and the double word's tests):
/// cross products, a 3x3 determinant, sums of products with cancellation,
/// products of degree 12 (the deepest a judgment takes), exact zeros.
template <class T>
std::vector<std::function<T(const std::vector<T>&)>> predicate_shapes() {
  using V = std::vector<T>;
  return {
      [](const V& x) -> T { return x[0] * x[1] - x[2] * x[3]; },
      [](const V& x) -> T { return x[0] * x[1] - x[1] * x[0]; },  // exactly 0
      [](const V& x) -> T { return (x[0] + x[1]) * (x[0] - x[1]) - (x[0] * x[0] - x[1] * x[1]); },  // exactly 0
      [](const V& x) -> T {
        return x[0] * (x[4] * x[8] - x[5] * x[7]) - x[1] * (x[3] * x[8] - x[5] * x[6]) + x[2] * (x[3] * x[7] - x[4] * x[6]);
      },
      [](const V& x) -> T {
        T p = x[0], q = x[6];
        for (int i = 1; i < 6; ++i) {
          p = p * x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
          q = q * x[static_cast<std::size_t>(i + 6)] * x[static_cast<std::size_t>(i + 6)];
        }
        return p * x[11] - q * x[5];  // degree 12
      },
      [](const V& x) -> T {
        T s = x[0] * x[1];
        for (int i = 1; i < 11; ++i) s = s - x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i + 1)];
        return s;
      },
      [](const V& x) -> T { return (x[0] * x[1] - x[2] * x[3]) * (x[4] * x[5] - x[6] * x[7]) + x[8] * x[9] * x[10] * x[11]; },
  };
}


/// Grasps of doubles appended to `out` until it holds `size`: coordinates
/// and normals uniform in [-4, 4], positions scaled by 2^e with e uniform in
/// [-range, range], mu = |x| / 2 (collinear draws skipped).
/// Whether a and b are at most n doubles apart (|a - b| <= n ulp of the
/// larger), for faithfully rounded values: two faithful roundings of one
/// real are at most 1 apart.  Exact zeros only match exact zeros.
inline bool within_ulps(double a, double b, int n) {
  if (a == b) return true;
  if (a == 0 || b == 0 || !std::isfinite(a) || !std::isfinite(b)) return false;
  const double m = std::fmax(std::fabs(a), std::fabs(b));
  return std::fabs(a - b) <= n * std::ldexp(1.0, std::ilogb(m) - 52);
}

inline void add_random_double_grasps(std::vector<grasp>& out, std::size_t size, std::mt19937_64& rng, int range) {
  std::uniform_real_distribution<double> x(-4, 4);
  std::uniform_int_distribution<int> e(-range, range);
  while (out.size() < size) {
    double p[3][3], n[3][3];
    const double s = std::ldexp(1.0, e(rng));
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) {
        p[i][d] = s * x(rng);
        n[i][d] = x(rng);
      }
    try {
      out.push_back(make_grasp(p, n, std::fabs(x(rng)) / 2));
    } catch (const std::invalid_argument&) {
    }
  }
}

inline contact planar(rational x, rational y, rational nx, rational ny,
                      std::optional<rational> mu = std::nullopt) {
  return contact{{x, y, 0}, {nx, ny, 0}, mu};
}

inline rational q(long p, long d = 1) {
  rational r(p, d);
  r.canonicalize();
  return r;
}

/// Random grasps whose sectors exist often: normals point roughly at the
/// centroid, tilted out of the plane by a small random amount; coordinates
/// are rationals with small numerators and denominators.
class random_grasps {
 public:
  explicit random_grasps(unsigned seed) : rng_(seed) {}

  rational small(long range, long den = 8) {
    std::uniform_int_distribution<long> n(-range * den, range * den);
    return q(n(rng_), den);
  }

  grasp next() {
    for (;;) {
      std::array<contact, 3> cs;
      for (auto& c : cs) c.position = {small(4), small(4), small(4)};
      const auto& r = cs;
      const vector_3 a = sub(r[1].position, r[0].position), b = sub(r[2].position, r[1].position);
      const vector_3 k = cross(a, b);
      if (sgn(k[0]) == 0 && sgn(k[1]) == 0 && sgn(k[2]) == 0) continue;
      vector_3 g;
      for (int d = 0; d < 3; ++d) g[d] = (r[0].position[d] + r[1].position[d] + r[2].position[d]) / 3;
      for (auto& c : cs) {
        const rational tilt = small(1, 16) / 4;
        for (int d = 0; d < 3; ++d) c.inward_normal[d] = g[d] - c.position[d] + small(1, 4) + tilt * k[d];
        if (sgn(c.inward_normal[0]) == 0 && sgn(c.inward_normal[1]) == 0 && sgn(c.inward_normal[2]) == 0)
          c.inward_normal[0] = 1;
      }
      std::uniform_int_distribution<long> m(1, 24);
      return grasp(cs, q(m(rng_), 16));
    }
  }

  static vector_3 sub(const vector_3& a, const vector_3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
  static vector_3 cross(const vector_3& a, const vector_3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }

  /// A grasp in the plane z = 0 with in-plane normals and mu in {1/2, 3/4, 1,
  /// 4/3}: every boundary direction is rational, and small integer data make
  /// exact degeneracies (rays through apexes, collinear rays, points on
  /// boundaries) frequent.
  grasp planar_degenerate() {
    static const long mus[4][2] = {{1, 2}, {3, 4}, {1, 1}, {4, 3}};
    std::uniform_int_distribution<long> c(-3, 3), m(0, 3);
    for (;;) {
      std::array<contact, 3> cs;
      for (auto& x : cs) x.position = {rational(c(rng_)), rational(c(rng_)), 0};
      const vector_3 k = cross(sub(cs[1].position, cs[0].position), sub(cs[2].position, cs[1].position));
      if (sgn(k[2]) <= 0) continue;  // keep K = +z
      bool ok = true;
      for (auto& x : cs) {
        x.inward_normal = {rational(c(rng_)), rational(c(rng_)), 0};
        ok = ok && (sgn(x.inward_normal[0]) != 0 || sgn(x.inward_normal[1]) != 0);
      }
      if (!ok) continue;
      const long* mu = mus[m(rng_)];
      const rational mq = q(mu[0], mu[1]);
      if (m(rng_) < 2 && !place_on_boundary(cs, mq)) continue;
      return grasp(cs, mq);
    }
  }

  /// Moves C3 so that a crossing of the boundary rays of S1 and S2 lies exactly
  /// on a boundary ray of S3 (the paper's "on the boundary" case).
  bool place_on_boundary(std::array<contact, 3>& cs, const rational& mu) {
    auto dir = [&](const vector_3& n, int side) {
      const rational sd = side ? mu : rational(-mu);
      return std::array<rational, 2>{n[0] - sd * n[1], n[1] + sd * n[0]};
    };
    std::uniform_int_distribution<int> pick(0, 3);
    const int x = pick(rng_) % 2, y = pick(rng_) % 2;
    const auto a = dir(cs[0].inward_normal, x), b = dir(cs[1].inward_normal, y);
    const rational den = a[0] * b[1] - a[1] * b[0];
    if (sgn(den) == 0) return false;
    const rational ex = cs[1].position[0] - cs[0].position[0], ey = cs[1].position[1] - cs[0].position[1];
    const rational t = (ex * b[1] - ey * b[0]) / den, u = (ex * a[1] - ey * a[0]) / den;
    if (sgn(t) <= 0 || sgn(u) <= 0) return false;
    const rational px = cs[0].position[0] + t * a[0], py = cs[0].position[1] + t * a[1];
    const auto d3 = dir(cs[2].inward_normal, pick(rng_) % 2);
    const rational back = q(1 + pick(rng_), 2);
    cs[2].position = {px - back * d3[0], py - back * d3[1], 0};
    const vector_3 k = cross(sub(cs[1].position, cs[0].position), sub(cs[2].position, cs[1].position));
    return sgn(k[2]) > 0;
  }

  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
};

/// An exact rotation: the product of Pythagorean-triple rotations about z, x, y.
using matrix_3 = std::array<std::array<rational, 3>, 3>;

inline matrix_3 multiply(const matrix_3& a, const matrix_3& b) {
  matrix_3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      c[i][j] = 0;
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    }
  return c;
}

/// Rotation about axis `axis` by the angle with cos = a/c, sin = b/c, a^2 + b^2 = c^2.
inline matrix_3 pythagorean_rotation(int axis, long a, long b, long c) {
  const rational co = q(a, c), si = q(b, c);
  matrix_3 m;
  for (auto& row : m) row = {0, 0, 0};
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  m[axis][axis] = 1;
  m[u][u] = co;
  m[u][v] = -si;
  m[v][u] = si;
  m[v][v] = co;
  return m;
}

inline vector_3 apply(const matrix_3& m, const vector_3& x) {
  vector_3 y;
  for (int i = 0; i < 3; ++i) y[i] = m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2];
  return y;
}

/// g with every position times s (s > 0: the same grasp at another scale).
inline grasp scaled(const grasp& g, const rational& s) {
  std::array<contact, 3> cs = g.contacts();
  for (auto& c : cs)
    for (auto& x : c.position) x *= s;
  return grasp(cs, g.friction_coefficient());
}

}  // namespace concur::test
