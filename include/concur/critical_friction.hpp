#pragma once
/// @file critical_friction.hpp
/// The critical friction coefficient of a grasp, exactly: the mu at which it
/// becomes force-closure (mu*) and the mu at which its concurrent polygon
/// becomes 2-dimensional (mu_T*); the friction profile; friction margins
/// (docs/critical-friction.md).
///
/// Convention (strict): force closure holds exactly for mu > mu*.  At mu* the
/// grasp is NOT force-closure (the sectors and the force conditions are
/// open), and `judge` at mu* itself says false.  Likewise the polygon is
/// 2-dimensional exactly for mu > mu_T*.
///
/// Per-contact friction (some contact carries its own mu_i): the natural
/// generalisation is a common scale lambda of all the coefficients, mu_i(lambda)
/// = lambda mu_i (the grasp's mu for contacts without their own).  The result
/// then holds lambda* (`parameter == scale`): the grasp is force-closure
/// exactly for lambda > lambda*; lambda* < 1 means it is force-closure as given.

#include "concur/grasp.hpp"
#include "concur/polygon.hpp"

#include <gmpxx.h>

#include <optional>
#include <string>
#include <vector>

namespace concur {

/// What makes a critical value (docs/critical-friction.md, the event theorem).
enum class friction_event {
  sector_appears,  ///< D_i = 0: the contact plane becomes tangent to cone i (contacts: {i})
  pinch,           ///< a boundary of sector j runs along the edge towards contact k (contacts: {j, k})
  concurrent,      ///< one boundary line of each sector pass through one point (contacts: {1, 2, 3})
  parallel         ///< a boundary line of sector i is parallel to one of sector j (contacts: {i, j})
};
const char* to_string(friction_event e);

struct friction_event_info {
  friction_event kind = friction_event::sector_appears;
  std::vector<int> contacts;  ///< 1-based, as the paper numbers them
  /// Which boundary of each sector in `contacts` takes part, '+' (d_i+) or
  /// '-' (d_i-), for pinch (of sector j), concurrent (of sectors 1, 2, 3) and
  /// parallel (of sectors i, j); empty for sector_appears, and when interval
  /// arithmetic at the value (MPFR, directed rounding, the value's interval
  /// refined to 2^-256) cannot single one pattern out.  Exactness: certified
  /// (every other pattern is proved nonzero there; one must vanish).
  std::string boundaries;
};

/// An exact real number x >= 0 (a critical value of u = mu^2, or of lambda^2
/// for a per-contact grasp), or +infinity.
///
/// Representation: `polynomial` (integer coefficients of u^0, u^1, ...,
/// squarefree, primitive, positive leading coefficient; not necessarily
/// irreducible) has exactly one root in the closed interval [lower, upper],
/// and that root is x.  When x is rational, `rational_value` holds it (and
/// lower == upper == x, polynomial of degree 1).
/// Exactness: exact.
struct critical_value {
  bool infinite = false;
  std::vector<mpz_class> polynomial;
  rational lower, upper;
  std::optional<rational> rational_value;  ///< u* when rational
  std::optional<rational> mu;               ///< sqrt(u*) when that is rational too
  /// sqrt(u*), the critical coefficient itself: the binary64 nearest to it
  /// (correctly rounded; +inf when infinite or beyond binary64, 0 when below
  /// its range).  Exactness: correctly rounded approximation.
  double approx = 0;
  /// The events that vanish at this value (several when they coincide).
  std::vector<friction_event_info> events;

  /// Rational bounds lo <= sqrt(u*) <= hi with hi - lo <= 2^-bits * hi
  /// (refined by exact bisection; lo == hi when mu is rational).
  /// @pre !infinite.
  std::pair<rational, rational> mu_bounds(unsigned bits) const;
  /// sqrt(u*) as a decimal with `digits` significant digits, rounded to
  /// nearest (e.g. "8.27661e-3"), certified: refined until both bounds give
  /// the same text ("inf" when infinite).
  std::string mu_decimal(int digits) const;
};

/// Which parameter a critical_friction result is expressed in.
enum class friction_parameter {
  mu,    ///< the grasp-wide coefficient (no contact carries its own)
  scale  ///< a common factor of every contact's coefficient (per-contact mu_i)
};

/// The critical values of one grasp.
struct critical_friction {
  friction_parameter parameter = friction_parameter::mu;
  critical_value force_closure;  ///< mu* (or lambda*)
  critical_value polygon;        ///< mu_T* (or lambda_T*): T is 2-dimensional for mu > mu_T*
  /// How many exact judgments decided the gaps between candidate values.
  int judgments = 0;
};

/// What critical_mu computes.
struct critical_options {
  /// Also mu_T* (the parallel-boundary events and the polygon's judgments);
  /// when false, `polygon` is left infinite with no events.
  bool polygon = true;
};

/// Computes mu* and mu_T* of a grasp: every candidate value (the event
/// theorem) is isolated exactly with CGAL's Algebraic_kernel_d_1, and the
/// verdict on the gaps between them decided by the exact judge at the
/// simplest rational inside each (bisection: monotone in mu).
/// The grasp's own mu is not used (except for per-contact grasps, whose
/// coefficients give the directions of the scale).
/// @throws std::runtime_error when the algebraic computation fails (CGAL
///         CORE reports an error); never for a valid grasp in tests.
/// @throws std::invalid_argument naming `contacts[i].edges` for a grasp with
///         a pyramid cone (no friction coefficient to vary), as profile() does.
critical_friction critical_mu(const grasp& g, const critical_options& options = {});

/// mu / mu*, the friction margin (for a per-contact grasp, 1 / lambda*):
/// above 1 the grasp is force-closure, at or below it is not.  +inf when
/// mu* = 0 and mu > 0; 0 when mu* is infinite.  Exactness: correctly rounded
/// up to 2 ulps (docs/critical-friction.md).
double friction_margin(const grasp& g, const critical_friction& c);

/// P(force closure) = P(mu > mu*) for a random friction coefficient.
/// Normal(mean, sd): Phi((mean - mu*) / sd); uniform(a, b): the clamped
/// (b - mu*) / (b - a); samples: the fraction of samples > mu* (decided
/// exactly, each sample taken as its binary value).  Doubles from the
/// correctly rounded mu*.
double probability_normal(const critical_value& c, double mean, double sd);
double probability_uniform(const critical_value& c, double low, double high);
double probability_samples(const critical_value& c, const std::vector<double>& samples);

/// One piece of the friction profile: the verdicts on an open interval of
/// mu (or lambda), or at one breakpoint.
struct profile_verdicts {
  bool criterion = false;
  polygon_kind kind = polygon_kind::empty;
  bool bounded = true;
  bool force_closure = false;
};
struct profile_piece {
  /// The interval (from, to) between two breakpoints; `to` infinite on the last.
  critical_value from, to;
  rational sample;  ///< the rational mu (or lambda) the verdicts were judged at
  profile_verdicts verdicts;
};
struct profile_point {
  critical_value at;
  /// The verdicts at the breakpoint itself: judged when mu there is rational;
  /// empty when irrational (the judge takes rational coefficients).
  std::optional<profile_verdicts> verdicts;
};
struct friction_profile {
  friction_parameter parameter = friction_parameter::mu;
  /// Breakpoints in increasing order, starting at 0: every value where some
  /// verdict (criterion, polygon kind or boundedness, force closure) changes
  /// between the intervals on its two sides, or at the point itself.
  std::vector<profile_point> breakpoints;
  /// pieces[k] lies between breakpoints[k] and breakpoints[k + 1] (the last
  /// one to infinity); equal verdicts on both sides of a candidate merge.
  std::vector<profile_piece> pieces;
};

/// The friction profile over mu in [0, inf) (docs/critical-friction.md).
friction_profile profile(const grasp& g);

}  // namespace concur
