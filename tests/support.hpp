#pragma once
// Shared helpers for the tests: grasp builders and seeded random grasps.

#include <concur/grasp.hpp>

#include <array>
#include <random>

namespace concur::test {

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

}  // namespace concur::test
