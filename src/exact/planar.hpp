#pragma once
/// @file planar.hpp
/// A grasp's numbers reduced to exact planar data: the integer apexes and
/// sector boundary data, and the interval frame enclosing them.
///
/// Positions are first scaled by the lcm L of their denominators (R_i = L r_i)
/// and each normal by the lcm of its own, so all data are integers.  The
/// contact plane is mapped to 2D by M(x) = (2^e x . u, x . v) with u = R2 - R1,
/// v = K x u and 2^e ~ |K| (so both axes have one scale: |v| = |K| |u|).  M is
/// linear with determinant 2^e |u|^2 |K|^2 > 0 on the plane, so
/// it keeps lines, rays, incidences and the orientation cross(a, b) =
/// (a x b) . K up to a positive factor.  Apexes are M(R_i - R1); each
/// contact's boundary directions are d_i(+/-) = S_i +/- sqrt(D_i) W_i with
///   S_i = q N k M(n),  W_i = M(K x n),  D_i = (p^2 (N k - c^2) - q^2 c^2) N,
/// (mu = p/q, c = n . K, N = |n|^2, k = |K|^2), the spec's s_i +/- sqrt(D) w_i
/// times the positive q N / k: M(s) = k M(n) because M(K) = 0, and
/// M(w) = k M(K x n).  No sign changes.
///
/// Exactness: the integer data and sector existence are exact; the interval
/// frame rigorously encloses the integer data scaled by powers of two.
/// Thread-safety: a planar_data completes its integer data lazily (const
/// methods write mutable members): one thread at a time.

#include <gmpxx.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "concur/tie_level.hpp"
#include "exact/dw_ball.hpp"
#include "exact/embedding.hpp"
#include "exact/frame.hpp"

namespace concur::detail {

/// A grasp's numbers as the exact layer reads them: rationals in lowest
/// terms, viewed (not copied).  The contacts must not be collinear or
/// coincident and no normal zero (concur::grasp checks this).
struct planar_input {
  std::array<const std::array<mpq_class, 3>*, 3> position, normal;
  std::array<const mpq_class*, 3> mu;  ///< the friction coefficient at each contact
  /// Contact i's pyramid edges (contact::edges), or null for its circular cone.
  std::array<const std::vector<std::array<mpq_class, 3>>*, 3> edges{};
  bool has_pyramid() const { return edges[0] || edges[1] || edges[2]; }
};

/// Exact, integer planar data of one sector (meaningful when it exists).
struct sector_exact {
  bool exists = false;
  bool tangent = false;
  std::array<mpz_class, 2> s, w;  ///< 2D images of s_i, w_i, scaled (s also when tangent)
  mpz_class d;                    ///< radicand (0 when the sector does not exist)
  /// How close existence was: exact when tangent (D = 0), near when a double
  /// evaluation of D's numerator could not know its sign (sector_near_tie).
  tie_level tie = tie_level::none;
  // The pyramid model (src/exact/pyramid.cpp): s and w are M(b+) + M(b-) and
  // M(b+) - M(b-), D = 1, so that the boundaries are 2 M(b-+).
  std::size_t pyramid_edges = 0;                      ///< m for a pyramid, 0 for the circular cone
  std::array<std::array<mpz_class, 3>, 2> boundary3;  ///< pyramid: b-, b+ in the object frame (integers), when exists
  // The integer setup's tangents for the printed angles (angles.cpp), as
  // balls from the exact integers (angle_integers): tan^2 delta = c2 / perp
  // and the circular cone's tan^2 psi = num / den (when it has a sector).
  bool angle_balls = false;  ///< set (the integer setup, not the lazy one)
  bool cone_sector = false;  ///< the circular cone at mu has a sector (perp > 0, num > 0): exact
  scaled_ball tan2_delta, tan2_psi;
};

/// The integer setup's axes, for the multi-precision stages that map frame
/// points back (area.cpp): positions R_i = L r_i (L the lcm of their
/// denominators), u = R_2 - R_1, K = u x (R_3 - R_2), v = K x u, and
/// |K|^2, |u|^2, |v|^2.  Exact.
struct integer_axes {
  mpz_class l, kk, uu, vv;
  std::array<mpz_class, 3> u, v;
};
integer_axes integer_axes_of(const planar_input& in);

/// Contact i's integers for its angles (angles.hpp), with c = n.K, N =
/// |n|^2, k = |K|^2, perp = N k - c^2 and mu = p / q: tan^2 delta = c2 /
/// perp (perp = 0: 90 degrees), and the circular cone's tan^2 psi = num /
/// den, num = p^2 perp - q^2 c^2, den = q^2 N k (no sector when num <= 0).
/// Exact.
struct angle_integers {
  mpz_class c2, perp, num, den;
};
std::array<angle_integers, 3> angle_integers_of(const planar_input& in);

class planar_data {
 public:
  /// `from_doubles = false` forces the integer setup (tests).  The setup
  /// also fills `embedding`, the approximate map back to the object frame.
  /// The numbers `in` views must outlive the planar_data (the lazy setup
  /// reads them again for its integers).
  planar_data(const planar_input& in, bool from_doubles, plane_embedding& embedding);
  planar_data(const planar_data&) = delete;
  planar_data& operator=(const planar_data&) = delete;

  /// Existence, tangency, tie level and the approximate angles of sector i.
  /// Its integer data (s, w, d) are valid only through exact_sector().
  const sector_exact& sector(int i) const {
    if (tie_pending_[static_cast<std::size_t>(i)]) ensure_integers();  // its tie level needs them
    return sectors_[static_cast<std::size_t>(i)];
  }
  /// Sector i with its integer data.
  const sector_exact& exact_sector(int i) const {
    ensure_integers();
    return sectors_[static_cast<std::size_t>(i)];
  }
  bool all_sectors_exist() const { return sectors_[0].exists && sectors_[1].exists && sectors_[2].exists; }
  /// Whether sector i exists (exact; without its tie level).
  bool sector_exists(int i) const { return sectors_[static_cast<std::size_t>(i)].exists; }
  /// Integer 2D apex of contact i.
  const std::array<mpz_class, 2>& apex(int i) const {
    ensure_integers();
    return apex_[static_cast<std::size_t>(i)];
  }
  /// Every direction rational (every radicand a perfect square, folded to 1).
  bool rational_directions() const {
    ensure_integers();
    return rational_;
  }
  /// The interval frame is the exact one scaled by powers of two: apexes by
  /// 2^-apex_exponent(), contact i's directions by 2^-direction_exponent(i),
  /// with S_i 2^-g, W_i 2^(h - g), D_i 2^-2h, g = direction_exponent(i),
  /// h = radicand_exponent(i).
  const frame<interval>& interval_frame() const { return interval_frame_; }
  long apex_exponent() const { return apex_exponent_; }
  /// The frame's first axis is scaled by 2^iso() (docs/math.md 3).
  long iso() const { return iso_; }
  long direction_exponent(int i) const { return direction_exponent_[static_cast<std::size_t>(i)]; }
  long radicand_exponent(int i) const {
    ensure_integers();
    return radicand_exponent_[static_cast<std::size_t>(i)];
  }
  /// Whether the setup came straight from double inputs (the integer data
  /// then follow on first use).
  bool from_doubles() const { return doubles_ != nullptr; }
  /// Contact i's position as the double inputs, when from_doubles().
  const std::array<double, 3>& double_position(int i) const { return doubles_->position[static_cast<std::size_t>(i)]; }
  /// The lazy setup's inputs and its scales in the inputs' own terms (L = 1):
  /// the interval frame's apexes are M_r(r_i - r_1) 2^-a_r, its directions
  /// (N k M_r(n) -+ sqrt(num N) M_r(K_r x n)) 2^-g_r[i], M_r's first axis
  /// scaled by 2^iso_r (set_up_lazily).  Only when from_doubles().
  struct double_inputs {
    std::array<std::array<double, 3>, 3> position, normal;
    std::array<double, 3> mu;
    long a_r = 0, iso_r = 0;
    std::array<long, 3> g_r{};
  };
  const double_inputs& doubles() const { return *doubles_; }
  /// What the faithful angles and the double-word frame both compute from
  /// the double inputs, in double-word balls (dw_ball.hpp): u = r_2 - r_1,
  /// K = u x (r_3 - r_2), |K|^2, and for each contact n.K, |n|^2 and
  /// |n|^2 |K|^2.  Computed once, on first use (in rounding to nearest,
  /// which the balls' algorithms need; set if the caller's mode is another).
  /// Only when from_doubles().
  struct double_balls {
    bvec3 u, k;
    dw_ball kk;
    std::array<dw_ball, 3> c, nn, nk;
  };
  const double_balls& balls() const;
  /// The integer setup's axes of this grasp (integer_axes_of), kept when the
  /// integer setup ran, else computed on first use.
  const integer_axes& axes() const;

 private:
  // Two setups.  Inputs that are all doubles of moderate exponent: the
  // interval frame straight from the doubles (set_up_lazily), scaled to
  // enclose the integer data, which are computed on first use
  // (ensure_integers) -- most grasps never need them.  Any other input (and
  // pyramids): integer data first (integers(in, &e)), the interval frame
  // enclosing them.
  bool set_up_lazily(const planar_input& in, plane_embedding& e);
  /// The integer data; with `e` (the constructor) also the interval frame,
  /// the approximations and the embedding, without (lazily after the double
  /// setup) the integers alone.
  void integers(const planar_input& in, plane_embedding* e) const;
  void ensure_integers() const {
    if (doubles_ && !integers_ready_) build_integers();
  }
  void build_integers() const;
  std::unique_ptr<double_inputs> doubles_;  ///< the lazy setup's inputs as doubles
  mutable std::unique_ptr<double_balls> balls_;  ///< balls()', on first use
  planar_input input_;                       ///< and as the rationals (viewed)
  mutable bool integers_ready_ = false;
  long iso_ = 0;  ///< the frame's first axis is scaled by 2^iso_ (integer data)
  // Lazily completed caches (integer data) are mutable.
  mutable std::array<sector_exact, 3> sectors_;
  mutable std::array<std::array<mpz_class, 2>, 3> apex_;
  mutable bool rational_ = false;
  mutable std::optional<integer_axes> axes_;  ///< axes()'
  /// Sector i's tie level waits for the integers (the double setup could not
  /// settle its exponents).
  mutable std::array<bool, 3> tie_pending_{};
  frame<interval> interval_frame_;
  long apex_exponent_ = 0;
  std::array<long, 3> direction_exponent_{};
  mutable std::array<long, 3> radicand_exponent_{};
};

}  // namespace concur::detail
