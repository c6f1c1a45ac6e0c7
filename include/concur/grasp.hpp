#pragma once
/// @file grasp.hpp
/// The input model: three frictional point contacts held as exact rationals.

#include <gmpxx.h>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace concur {

/// An exact rational number (GMP).
using rational = mpq_class;

/// A 3D vector (or point) with exact rational coordinates, in the object frame.
using vector_3 = std::array<rational, 3>;

/// One hard-finger contact.
struct contact {
  vector_3 position;       ///< contact point r_i, object frame
  vector_3 inward_normal;  ///< surface normal pointing into the object; any length > 0
  /// Per-contact friction coefficient; overrides the grasp's when set.
  std::optional<rational> friction_coefficient;
  /// The pyramid model (docs/pyramids.md): the friction cone's edge
  /// directions, given in the same convention as the normal (each with
  /// edge . normal > 0), 3 to max_pyramid_edges of them, not all in one
  /// plane.  The contact's forces are then the cone they span, and the
  /// friction coefficient serves only the comparison with the circular
  /// cone.  Empty: the circular cone of the contact's friction coefficient.
  std::vector<vector_3> edges = {};
};

/// The most edges a pyramid may have (the wedge costs O(m^2) per contact).
constexpr std::size_t max_pyramid_edges = 64;

namespace detail {
struct grasp_access;
}

/// The largest number a grasp may hold: numerator and denominator (in lowest
/// terms) of at most this many bits each, about 460 decimal digits or
/// exponents up to about +-460 (every binary64 value fits, 1e400 too).  It
/// bounds the work of one judgment: the exact fallback multiplies inputs
/// together, and widely mixed magnitudes beyond it took minutes a line
/// (docs/reliability.md).
constexpr std::size_t max_number_bits = 1536;

/// A validated three-finger grasp.
///
/// Sign conventions: the contact plane normal is K = (r2 - r1) x (r3 - r2)
/// (not normalised), and in-plane orientation is cross(a, b) := (a x b) . K,
/// so the contact triangle r1 r2 r3 is counter-clockwise seen from K.
///
/// @throws std::invalid_argument (from the constructor) naming the field and
///         its value when a normal is zero, a friction coefficient is
///         negative, a number needs more than max_number_bits, the
///         contacts are coincident or collinear (K = 0), or a pyramid is
///         invalid (fewer than 3 or more than max_pyramid_edges edges, an
///         edge zero or not pointing into the object, all edges in one plane).
/// Exactness: exact (all data are rationals).
class grasp {
 public:
  grasp(std::array<contact, 3> contacts, rational friction_coefficient);

  const contact& operator[](int i) const { return contacts_[static_cast<std::size_t>(i)]; }
  const std::array<contact, 3>& contacts() const { return contacts_; }
  /// The grasp-wide friction coefficient mu.
  const rational& friction_coefficient() const { return mu_; }
  /// The friction coefficient in force at contact i (0-based): its own, else mu.
  const rational& friction_coefficient(int i) const;
  /// Whether some contact has a pyramid cone (contact::edges).
  bool has_pyramid() const {
    return !contacts_[0].edges.empty() || !contacts_[1].edges.empty() || !contacts_[2].edges.empty();
  }

 private:
  friend struct detail::grasp_access;
  grasp() = default;  // for the library's readers, which fill a grasp in place and validate() it
  /// The constructor's checks; `canonical`: the rationals are in lowest terms already.
  void validate(bool canonical = false);
  void check_not_collinear() const;  // throws std::invalid_argument naming "contacts"
  std::array<contact, 3> contacts_;
  rational mu_;
};

/// A grasp from doubles, each taken as its exact binary value.
/// `positions[i]`, `inward_normals[i]` are contact i's (0-based); `per_contact_mu`
/// may be null.
/// @throws std::invalid_argument for a non-finite value (naming it) and for
///         everything grasp's constructor rejects.
/// Exactness: exact (no rounding: a double is a dyadic rational).
grasp make_grasp(const double (&positions)[3][3], const double (&inward_normals)[3][3],
                 double friction_coefficient, const double* per_contact_mu = nullptr);
/// As above from std::array (contact i's coordinates in positions[i]).
grasp make_grasp(const std::array<std::array<double, 3>, 3>& positions,
                 const std::array<std::array<double, 3>, 3>& inward_normals, double friction_coefficient,
                 const std::array<double, 3>* per_contact_mu = nullptr);
/// As above from strided memory: coordinate d of contact i at
/// `data[i * contact_stride + d * coord_stride]` (strides in doubles), for
/// positions and normals alike; e.g. row-major 3x3 arrays (3, 1), or an
/// Eigen column-major Matrix3d with one contact per column (3, 1) or per row
/// (1, 3).  Nothing is copied before the exact values are taken.
grasp make_grasp_strided(const double* positions, const double* inward_normals, std::ptrdiff_t contact_stride,
                         std::ptrdiff_t coord_stride, double friction_coefficient,
                         const double* per_contact_mu = nullptr);

/// The same contacts with every normal negated (and every pyramid edge, given
/// in the normals' convention): a grasp given with outward normals (as most
/// mesh and grasp libraries store them) made inward, and back.
/// Exactness: exact.
grasp with_normals_reversed(const grasp& g);

/// The exact value of a finite double.
/// @throws std::invalid_argument naming `field` when `value` is NaN or infinite.
rational exact_value(double value, std::string_view field);

/// Parses an integer ("-12"), a decimal ("0.1", "-1.5e-3", taken exactly:
/// 0.1 is 1/10) or a fraction ("p/q", q != 0) into an exact rational.
/// Exponents are limited to |e| <= 100000 and the text to 100000 characters
/// (so that one absurd number cannot stall a batch).
/// @throws std::invalid_argument naming `field` and quoting `text`.
rational parse_rational(std::string_view text, std::string_view field);

/// The binary64 nearest to `value` (ties to even, subnormals honoured).
/// @throws std::invalid_argument naming `field` when it overflows to infinity.
/// Exactness: correctly rounded.
double nearest_double(const rational& value, std::string_view field);

/// Renders an exact rational as "p/q" or "p".
std::string to_string(const rational& value);

}  // namespace concur
