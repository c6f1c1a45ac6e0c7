// The input model: validated grasps of exact rationals, and reading numbers.
#include "concur/grasp.hpp"

#include <mpfr.h>

#include "exact/predicates.hpp"
#include "grasp_access.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace concur {
namespace {

std::string show(const vector_3& v) {
  return "(" + to_string(v[0]) + ", " + to_string(v[1]) + ", " + to_string(v[2]) + ")";
}

[[noreturn]] void fail(std::string_view field, const std::string& what) {
  throw std::invalid_argument(std::string(field) + ": " + what);
}

bool is_zero(const vector_3& v) { return sgn(v[0]) == 0 && sgn(v[1]) == 0 && sgn(v[2]) == 0; }

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// True when the filter shows K = (r2 - r1) x (r3 - r2) non-zero (the same
/// contact_plane_normal the exact test evaluates in rationals); false means
/// "not shown" (the exact test decides).  x~ is the quotient of the
/// numerator's and the denominator's doubles (each truncated, within 2^-52
/// relatively; the division rounds within 2^-52 in any mode), or mpq_get_d
/// (truncated) for integers beyond 960 bits: |x - x~| < 2^-49 |x~| for x~ of
/// normal size, the filter's input condition with m = |x~| (docs/math.md
/// section 3).
bool surely_not_collinear(const std::array<contact, 3>& cs) {
  using detail::filtered;
  std::array<std::array<filtered, 3>, 3> r;
  auto approx = [](const rational& x) {
    const mpz_srcptr n = x.get_num_mpz_t(), d = x.get_den_mpz_t();
    if (std::abs(n->_mp_size) > 15 || std::abs(d->_mp_size) > 15) return mpq_get_d(x.get_mpq_t());
    return mpz_get_d(n) / mpz_get_d(d);
  };
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      const rational& x = cs[static_cast<std::size_t>(i)].position[static_cast<std::size_t>(d)];
      const double v = approx(x), m = std::fabs(v);
      if (sgn(x) == 0) r[i][d] = filtered(0, 0, 0);
      else if (m >= 0x1p-60 && m <= 0x1p60) r[i][d] = filtered(v, m, 64);
      else return false;
    }
  for (const filtered& k : detail::contact_plane_normal(r))
    if (detail::filtered_sign(k).is_certain_nonzero()) return true;
  return false;
}

/// A pyramid's checks (contact::edges), in O(m): the count, each edge
/// non-zero, in lowest terms and into the object (edge . normal > 0, which
/// also makes the cone pointed), and not all in one plane (a flat pyramid
/// has no interior, and force closure asks for forces inside the cones).
template <class Lowest>
void check_pyramid(contact& c, const std::string& at, Lowest&& lowest) {
  const std::size_t m = c.edges.size();
  if (m < 3 || m > max_pyramid_edges)
    fail(at + ".edges", "a pyramid needs 3 to " + std::to_string(max_pyramid_edges) + " edges, got " +
                            std::to_string(m));
  for (std::size_t j = 0; j < m; ++j) {
    const std::string field = at + ".edges[" + std::to_string(j) + "]";
    vector_3& e = c.edges[j];
    for (int d = 0; d < 3; ++d) lowest(e[static_cast<std::size_t>(d)], [&] { return field + "[" + std::to_string(d) + "]"; });
    if (is_zero(e)) fail(field, "edge must be non-zero, got " + show(e));
    if (sgn(detail::dot3(e, c.inward_normal)) <= 0)
      fail(field, "edge " + show(e) + " does not point into the object (edge . normal = " +
                      to_string(detail::dot3(e, c.inward_normal)) + ", must be > 0; edges take the normal's convention)");
  }
  // Not all in one plane: a first edge not parallel to e_0, then one off their plane.
  std::size_t b = 1;
  while (b < m && is_zero(detail::cross3(c.edges[0], c.edges[b]))) ++b;
  bool solid = false;
  if (b < m) {
    const vector_3 plane = detail::cross3(c.edges[0], c.edges[b]);
    for (std::size_t j = 1; j < m && !solid; ++j) solid = sgn(detail::dot3(plane, c.edges[j])) != 0;
  }
  if (!solid) fail(at + ".edges", "the edges lie in one plane: a flat pyramid has no interior");
}

}  // namespace

std::string to_string(const rational& value) { return value.get_str(); }

grasp::grasp(std::array<contact, 3> contacts, rational friction_coefficient)
    : contacts_(std::move(contacts)), mu_(std::move(friction_coefficient)) {
  validate();
}

void grasp::validate(bool canonical) {
  // Lowest terms (a reader that made them so says canonical: gcds saved),
  // and no larger than max_number_bits, checked before anything prints one.
  auto lowest = [canonical](rational& x, const auto& field) {
    if (!canonical) x.canonicalize();
    assert(sgn(x.get_den()) > 0 && mpz_class(gcd(x.get_num(), x.get_den())) == 1);
    const std::size_t bits =
        std::max(mpz_sizeinbase(x.get_num_mpz_t(), 2), mpz_sizeinbase(x.get_den_mpz_t(), 2));
    if (bits > max_number_bits)
      fail(field(), "a number of " + std::to_string(bits) + " bits (numerator or denominator), beyond concur's limit of " +
                        std::to_string(max_number_bits) + " bits per number");
  };
  lowest(mu_, [] { return std::string("mu"); });
  if (sgn(mu_) < 0) fail("mu", "friction coefficient must be >= 0, got " + to_string(mu_));
  for (int i = 0; i < 3; ++i) {
    contact& c = contacts_[static_cast<std::size_t>(i)];
    const auto at = [i] { return "contacts[" + std::to_string(i) + "]"; };  // built only for a message
    for (int d = 0; d < 3; ++d) {
      lowest(c.position[static_cast<std::size_t>(d)], [&] { return at() + ".position[" + std::to_string(d) + "]"; });
      lowest(c.inward_normal[static_cast<std::size_t>(d)], [&] { return at() + ".normal[" + std::to_string(d) + "]"; });
    }
    if (is_zero(c.inward_normal)) fail(at() + ".normal", "inward normal must be non-zero, got " + show(c.inward_normal));
    if (c.friction_coefficient) {
      lowest(*c.friction_coefficient, [&] { return at() + ".mu"; });
      if (sgn(*c.friction_coefficient) < 0)
        fail(at() + ".mu", "friction coefficient must be >= 0, got " + to_string(*c.friction_coefficient));
    }
    if (!c.edges.empty()) check_pyramid(c, at(), lowest);
  }
  if (!surely_not_collinear(contacts_)) check_not_collinear();
}

void grasp::check_not_collinear() const {
  const vector_3 k = detail::contact_plane_normal<rational>(
      {contacts_[0].position, contacts_[1].position, contacts_[2].position});
  if (is_zero(k))
    fail("contacts", "positions " + show(contacts_[0].position) + ", " + show(contacts_[1].position) +
                         ", " + show(contacts_[2].position) +
                         " are coincident or collinear: no contact plane (K = 0)");
}

const rational& grasp::friction_coefficient(int i) const {
  const auto& own = contacts_[static_cast<std::size_t>(i)].friction_coefficient;
  return own ? *own : mu_;
}

rational exact_value(double value, std::string_view field) {
  if (!std::isfinite(value)) {
    std::ostringstream os;
    os << value;
    fail(field, "value must be finite, got " + os.str());
  }
  return rational(value);  // exact: every finite double is a dyadic rational
}

namespace {

/// A grasp from coordinates read by `position(i, d)` and `normal(i, d)`.
template <class Position, class Normal>
grasp grasp_of_doubles(Position&& position, Normal&& normal, double friction_coefficient,
                       const double* per_contact_mu) {
  std::array<contact, 3> cs;
  for (int i = 0; i < 3; ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    for (int d = 0; d < 3; ++d) {
      cs[i].position[d] = exact_value(position(i, d), at + ".position[" + std::to_string(d) + "]");
      cs[i].inward_normal[d] = exact_value(normal(i, d), at + ".normal[" + std::to_string(d) + "]");
    }
    if (per_contact_mu) cs[i].friction_coefficient = exact_value(per_contact_mu[i], at + ".mu");
  }
  return grasp(std::move(cs), exact_value(friction_coefficient, "mu"));
}

}  // namespace

grasp make_grasp_strided(const double* positions, const double* inward_normals, std::ptrdiff_t contact_stride,
                         std::ptrdiff_t coord_stride, double friction_coefficient, const double* per_contact_mu) {
  auto strided = [&](const double* base) {
    return [=](int i, int d) { return base[i * contact_stride + d * coord_stride]; };
  };
  return grasp_of_doubles(strided(positions), strided(inward_normals), friction_coefficient, per_contact_mu);
}

grasp make_grasp(const double (&positions)[3][3], const double (&inward_normals)[3][3],
                 double friction_coefficient, const double* per_contact_mu) {
  return grasp_of_doubles([&](int i, int d) { return positions[i][d]; },
                          [&](int i, int d) { return inward_normals[i][d]; }, friction_coefficient, per_contact_mu);
}

grasp make_grasp(const std::array<std::array<double, 3>, 3>& positions,
                 const std::array<std::array<double, 3>, 3>& inward_normals, double friction_coefficient,
                 const std::array<double, 3>* per_contact_mu) {
  return grasp_of_doubles([&](int i, int d) { return positions[i][d]; },
                          [&](int i, int d) { return inward_normals[i][d]; }, friction_coefficient,
                          per_contact_mu ? per_contact_mu->data() : nullptr);
}

grasp with_normals_reversed(const grasp& g) {
  std::array<contact, 3> cs = g.contacts();
  for (contact& c : cs) {
    for (rational& x : c.inward_normal) x = -x;
    for (vector_3& e : c.edges)
      for (rational& x : e) x = -x;
  }
  return grasp(std::move(cs), g.friction_coefficient());
}

rational parse_rational(std::string_view text, std::string_view field) {
  rational q;
  detail::read_rational(text, field, q);
  return q;
}

void detail::read_rational(std::string_view text, std::string_view field, rational& out) {
  auto bad = [&](const std::string& why) {
    fail(field, "not a number: \"" + std::string(text.substr(0, 64)) + (text.size() > 64 ? "...\"" : "\"") +
                    " (" + why + ")");
  };
  if (text.size() > 100000) return bad("longer than 100000 characters");
  std::size_t p = 0;
  const std::size_t n = text.size();
  bool negative = false;
  if (p < n && (text[p] == '+' || text[p] == '-')) negative = text[p++] == '-';
  const std::size_t int_begin = p;
  while (p < n && is_digit(text[p])) ++p;
  const std::string_view int_digits = text.substr(int_begin, p - int_begin);
  if (p < n && text[p] == '/') {  // p/q
    if (int_digits.empty()) return bad("expected digits before '/'");
    const std::size_t den_begin = ++p;
    while (p < n && is_digit(text[p])) ++p;
    if (p != n || p == den_begin) return bad("expected digits after '/'");
    const std::string_view den_digits = text.substr(den_begin);
    if (int_digits.size() <= 19 && den_digits.size() <= 19 && sizeof(unsigned long) >= sizeof(std::uint64_t)) {
      // Up to 19 digits each fit in 64 bits: read there and reduced by
      // their gcd, in place (no string, no GMP conversion).
      const auto value = [](std::string_view d) {
        std::uint64_t v = 0;
        for (const char c : d) v = v * 10 + static_cast<std::uint64_t>(c - '0');
        return v;
      };
      const std::uint64_t a = value(int_digits), b = value(den_digits);
      if (b == 0) return bad("zero denominator");
      const std::uint64_t g = std::gcd(a, b);  // b when a = 0: 0/1
      mpz_set_ui(out.get_num_mpz_t(), a / g);
      mpz_set_ui(out.get_den_mpz_t(), b / g);
      if (negative) mpq_neg(out.get_mpq_t(), out.get_mpq_t());
      return;
    }
    mpz_class num(std::string(int_digits), 10), den(std::string(den_digits), 10);
    if (sgn(den) == 0) return bad("zero denominator");
    out = rational(num, den);
    out.canonicalize();
    if (negative) mpq_neg(out.get_mpq_t(), out.get_mpq_t());
    return;
  }
  long scale = 0;  // value = digits * 10^scale, digits = int_digits frac_digits
  std::string_view frac_digits;
  if (p < n && text[p] == '.') {
    const std::size_t frac_begin = ++p;
    while (p < n && is_digit(text[p])) ++p;
    frac_digits = text.substr(frac_begin, p - frac_begin);
    scale = -static_cast<long>(p - frac_begin);
  }
  const std::size_t size = int_digits.size() + frac_digits.size();
  if (size == 0) return bad("expected digits");
  if (p < n && (text[p] == 'e' || text[p] == 'E')) {
    ++p;
    bool exp_negative = false;
    if (p < n && (text[p] == '+' || text[p] == '-')) exp_negative = text[p++] == '-';
    const std::size_t exp_begin = p;
    long e = 0;
    while (p < n && is_digit(text[p])) {
      if (e > 100000) return bad("exponent beyond +-100000");
      e = e * 10 + (text[p++] - '0');
    }
    if (p == exp_begin) return bad("expected exponent digits");
    if (e > 100000) return bad("exponent beyond +-100000");
    scale += exp_negative ? -e : e;
  }
  if (p != n) return bad("unexpected character '" + std::string(1, text[p]) + "'");
  // Zeros at either end of the digits change nothing (those at the end move
  // into the scale), and then up to 19 digits (a double's shortest text has
  // 17) fit in 64 bits, where lowest terms need no gcd: the only factors the
  // numerator can share with 10^-scale are 2s and 5s.
  // The digits' text is not put together (no string to allocate): digit k of
  // the concatenation is read from whichever part holds it.
  const auto digit = [&](std::size_t k) {
    return k < int_digits.size() ? int_digits[k] : frac_digits[k - int_digits.size()];
  };
  std::size_t first = 0;
  while (first < size && digit(first) == '0') ++first;
  if (first == size) return mpq_set_ui(out.get_mpq_t(), 0, 1);
  std::size_t last = size - 1;
  while (digit(last) == '0') --last;
  scale += static_cast<long>(size - 1 - last);
  if (last - first < 19 && sizeof(unsigned long) >= sizeof(std::uint64_t)) {
    std::uint64_t m = 0;
    for (std::size_t k = first; k <= last; ++k) m = m * 10 + static_cast<std::uint64_t>(digit(k) - '0');
    // In place: a one-limb numerator and denominator allocate nothing.
    mpz_ptr num = out.get_num_mpz_t(), den = out.get_den_mpz_t();
    if (scale >= 0) {
      mpz_ui_pow_ui(num, 10, static_cast<unsigned long>(scale));
      mpz_mul_ui(num, num, m);
      mpz_set_ui(den, 1);
    } else {
      // m / (2^a 5^b) with a = b = -scale, then common 2s and 5s cancelled.
      unsigned long a = static_cast<unsigned long>(-scale), b = a;
      const unsigned long twos = std::min<unsigned long>(static_cast<unsigned long>(__builtin_ctzll(m)), a);
      m >>= twos;
      a -= twos;
      while (b > 0 && m % 5 == 0) {
        m /= 5;
        --b;
      }
      mpz_set_ui(num, m);
      std::uint64_t five = 1;  // 5^b, when below 2^64 (b <= 27)
      for (unsigned long k = 0; k < b && b <= 27; ++k) five *= 5;
      if (b <= 27 && a < 64 && (five >> (63 - a)) == 0) {
        mpz_set_ui(den, five << a);  // one limb, as the denominator has already
      } else {
        mpz_ui_pow_ui(den, 5, b);
        mpz_mul_2exp(den, den, a);
      }
    }
    if (negative) mpz_neg(num, num);
    return;
  }
  std::string digits;
  digits.reserve(last + 1 - first);
  for (std::size_t k = first; k <= last; ++k) digits += digit(k);
  mpz_class m(digits, 10), ten_pow;
  mpz_ui_pow_ui(ten_pow.get_mpz_t(), 10, static_cast<unsigned long>(scale < 0 ? -scale : scale));
  out = scale >= 0 ? rational(m * ten_pow) : rational(m, ten_pow);
  out.canonicalize();
  if (negative) mpq_neg(out.get_mpq_t(), out.get_mpq_t());
}

double nearest_double(const rational& value, std::string_view field) {
  const mpfr_exp_t old_emin = mpfr_get_emin(), old_emax = mpfr_get_emax();
  mpfr_set_emin(-1073);  // binary64: subnormals down to 2^-1074
  mpfr_set_emax(1024);
  mpfr_t x;
  mpfr_init2(x, 53);
  int t = mpfr_set_q(x, value.get_mpq_t(), MPFR_RNDN);
  t = mpfr_subnormalize(x, t, MPFR_RNDN);
  const double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  mpfr_set_emin(old_emin);
  mpfr_set_emax(old_emax);
  if (!std::isfinite(d)) fail(field, "value " + to_string(value).substr(0, 64) + " overflows binary64");
  return d;
}

}  // namespace concur
