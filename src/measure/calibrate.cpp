#include "measure/calibrate.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "measure/bend.h"
#include "measure/linear.h"

namespace tsg {
namespace {

constexpr double k_ap_floor = 1e-3, distance_floor = 0.5;
constexpr std::uint32_t max_section_length = 200;  // 10 sections: 2000 particles, 48 um

BendResult measure(const TensegrityParams& p) {
  // Any push gives the same linear EI; this one keeps the numbers near 1.
  return bend_static(make_cantilever(p, 0, 1e-5));
}

double mode(const TensegrityParams& p) { return stiffest_mode(make_cantilever(p, 0, 1e-5).system); }

// Largest k_ap whose stiffest mode stays under `bound`. The mode is nearly affine in k_ap, so
// a secant search converges in a few steps; the result is then backed off until it is under.
double stable_k_ap(TensegrityParams p, double bound) {
  p.k_ap = k_ap_floor;
  const double f_floor = mode(p) - bound;
  if (f_floor >= 0) return 0;
  double k0 = k_ap_floor, f0 = f_floor, k1 = 0.3;
  p.k_ap = k1;
  double f1 = mode(p) - bound;
  for (int it = 0; it < 30 && std::abs(f1) > 1e-4 * bound; ++it) {
    const double k2 = std::max(k_ap_floor, k1 - f1 * (k1 - k0) / (f1 - f0));
    k0 = k1, f0 = f1, k1 = k2;
    p.k_ap = k1;
    f1 = mode(p) - bound;
  }
  p.k_ap = k1;
  while (mode(p) >= bound) p.k_ap *= 0.999;
  return p.k_ap;
}

// Largest anchor distance whose bending profile stays within 2 % of Eq. 28.
double beam_like_distance(TensegrityParams p) {
  double lo = p.anchor_distance, hi = 1000.0;
  p.anchor_distance = hi;
  if (measure(p).profile_max_error < 0.02) return hi;
  while (hi / lo > 1.01) {
    p.anchor_distance = std::sqrt(lo * hi);
    (measure(p).profile_max_error < 0.02 ? lo : hi) = p.anchor_distance;
  }
  return lo;
}

// EI is linear in k_ap: one step by ratio, repeated for round-off.
void set_k_ap(TensegrityParams& p, double ei_sim, double tolerance) {
  for (int it = 0; it < 4; ++it) {
    const double ei = measure(p).ei_sim;
    if (std::abs(ei / ei_sim - 1) < 0.1 * tolerance) break;
    p.k_ap *= ei_sim / ei;
  }
}

}  // namespace

namespace {

// What a formation reaches: k_ap from its floor to the stable maximum, and (unless fixed) the
// anchor distance from its floor to the beam-like maximum. EI grows with both.
struct Reach {
  double ei_min = 0, ei_max = 0;
  TensegrityParams high;  // the parameters of ei_max
};

Reach reach(const TensegrityParams& p, bool fix_distance, double bound) {
  TensegrityParams low = p;
  Reach r;
  r.high = p;
  if (!fix_distance) {
    low.anchor_distance = distance_floor;
    r.high.anchor_distance = beam_like_distance(p);
  }
  low.k_ap = k_ap_floor;
  r.high.k_ap = stable_k_ap(r.high, bound);
  if (r.high.k_ap <= 0)
    throw ParameterError("calibrate: no k_ap keeps this formation stable (k_pp " + number(p.k_pp) +
                         ", k_aa " + number(p.k_aa) + "); lower k_aa or k_pp");
  r.ei_min = measure(low).ei_sim;
  r.ei_max = measure(r.high).ei_sim;
  return r;
}

}  // namespace

CalibrateResult calibrate(const CalibrateRequest& q) {
  require_positive("calibrate: the target EI", q.ei_sim);
  validate(q.start);
  CalibrateResult r;
  if (!q.stability_limited) {
    r.params = q.start;
    set_k_ap(r.params, q.ei_sim, q.tolerance);
    r.ei_sim = measure(r.params).ei_sim;
    r.relative_error = r.ei_sim / q.ei_sim - 1;
    r.stiffest_mode = mode(r.params);
    r.limit = HUGE_VAL;
    r.ei_min = 0;
    r.ei_max = HUGE_VAL;
    return r;
  }
  const double bound = q.margin * stability_limit(q.drag);
  r.limit = stability_limit(q.drag);
  TensegrityParams p = q.start;
  Reach range = reach(p, q.fix_anchor_distance, bound);

  // Above the ceiling of this length, and the length not fixed: longer sections (EI grows as
  // section_length^2.2) — doubling, then bisection on the smallest that reaches.
  if (!q.fix_length && q.ei_sim > range.ei_max * (1 + q.tolerance)) {
    // A target far beyond even the longest sections is refused now, not after measuring them
    // (10 s and more): a hundred times the ceiling the 2.2 power foresees.
    const double foreseen = range.ei_max *
                            std::pow(double(max_section_length) / double(p.section_length), 2.2);
    if (q.ei_sim > 100 * foreseen)
      throw ParameterError("calibrate: target EI_sim " + number(q.ei_sim) +
                           " is far beyond what this formation reaches while stable and "
                           "beam-like (about " +
                           number(foreseen) + " at section_length " +
                           std::to_string(max_section_length) +
                           "); change n_sections or bridge, or the units");
    std::uint32_t lo = p.section_length, hi = p.section_length;
    Reach at_hi = range;
    while (q.ei_sim > at_hi.ei_max && hi < max_section_length) {
      lo = hi;
      hi = std::min(2 * hi, max_section_length);
      p.section_length = hi;
      at_hi = reach(p, q.fix_anchor_distance, bound);
    }
    while (hi - lo > 1) {
      p.section_length = (lo + hi) / 2;
      const Reach mid = reach(p, q.fix_anchor_distance, bound);
      if (q.ei_sim > mid.ei_max)
        lo = p.section_length;
      else
        hi = p.section_length, at_hi = mid;
    }
    p.section_length = hi;
    range = at_hi;
  }
  r.ei_min = range.ei_min;
  r.ei_max = range.ei_max;
  if (q.ei_sim < r.ei_min * (1 - q.tolerance) || q.ei_sim > r.ei_max * (1 + q.tolerance))
    throw ParameterError(
        "calibrate: target EI_sim " + number(q.ei_sim) +
        " is outside what this formation reaches while stable and beam-like: " + number(r.ei_min) +
        " to " + number(r.ei_max) + (q.fix_anchor_distance ? " (anchor distance fixed)" : "") +
        (q.fix_length ? " (length fixed)"
                      : " (up to section_length " + std::to_string(max_section_length) + ")") +
        "; change n_sections, section_length or bridge");
  const TensegrityParams high = range.high;

  // First k_ap alone, by ratio; if it leaves [floor, stable], move the anchor distance
  // (bisection on its logarithm at the bounding k_ap), then set k_ap by ratio again.
  const double k0 = p.k_ap;
  p.k_ap = k0 * q.ei_sim / measure(p).ei_sim;
  const double k_max = stable_k_ap(p, bound);
  if (!q.fix_anchor_distance && (p.k_ap > k_max || p.k_ap < k_ap_floor)) {
    const bool up = p.k_ap > k_max;
    double lo = up ? p.anchor_distance : distance_floor;
    double hi = up ? high.anchor_distance : p.anchor_distance;
    for (int it = 0; it < 60; ++it) {
      p.anchor_distance = std::sqrt(lo * hi);
      p.k_ap = up ? stable_k_ap(p, bound) : k_ap_floor;
      (measure(p).ei_sim < q.ei_sim ? lo : hi) = p.anchor_distance;
      if (hi / lo < 1.001) break;
    }
    p.anchor_distance = hi;  // EI there is just above the target: k_ap comes down to it
    p.k_ap = up ? stable_k_ap(p, bound) : k_ap_floor;
  }
  set_k_ap(p, q.ei_sim, q.tolerance);
  r.params = p;
  r.ei_sim = measure(p).ei_sim;
  r.relative_error = r.ei_sim / q.ei_sim - 1;
  r.stiffest_mode = mode(p);
  if (std::abs(r.relative_error) > q.tolerance || r.stiffest_mode >= bound)
    throw NumericalError("calibrate: did not converge (EI_sim " + number(r.ei_sim) + " for " +
                             number(q.ei_sim) + ")",
                         0, 0);
  return r;
}

CalibrateResult calibrate_overdamped(const TensegrityParams& start, double ei_sim,
                                     double tolerance) {
  CalibrateRequest q;
  q.start = overdamped_params(start);
  q.ei_sim = ei_sim;
  q.tolerance = tolerance;
  q.stability_limited = false;
  return calibrate(q);
}

std::string toml_snippet(const TensegrityParams& p) {
  return "[[object]]\nname = \"microtubule\"\ntype = \"tensegrity\"\n" + toml_lines(p);
}

}  // namespace tsg
