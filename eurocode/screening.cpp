#include "eurocode/screening.hpp"

#include <sstream>
#include <stdexcept>

#include "eurocode/frequency_limits.hpp"

namespace viaduct::eurocode {
namespace {
std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}
}  // namespace

const char* to_string(ScreeningDecision d) {
  switch (d) {
    case ScreeningDecision::required: return "required";
    case ScreeningDecision::not_required: return "not_required";
    case ScreeningDecision::cannot_decide: return "cannot_decide";
  }
  return "?";
}

ScreeningResult dynamic_analysis_required(const ScreeningInput& in) {
  if (!(in.span_m > 0) || !(in.n0_hz > 0) || !(in.max_line_speed_m_per_s > 0))
    throw std::invalid_argument("dynamic_analysis_required: span, n0 and line speed must be > 0");
  ScreeningResult r;
  // EN 1991-2 Fig. 6.9 [Vs] (the fact sheet's verification table: "torsion check n_T > 1.2 n0"): the box
  // n_T > 1.2 n0. A deck whose torsional frequency is known and not above 1.2 n0 takes no "not required"
  // route, whichever branch led there (issue 40: the V <= 200 km/h branches as recalled do not ask n_T; a
  // torsional mode that close to n0 is the dynamic analysis's to read).
  auto done = [&](ScreeningDecision d, std::string why) {
    if (d == ScreeningDecision::not_required && in.torsion_frequency_hz && !(*in.torsion_frequency_hz > 1.2 * in.n0_hz)) {
      r.path.push_back("n_T = " + num(*in.torsion_frequency_hz) + " Hz <= 1.2 n0 = " + num(1.2 * in.n0_hz) + " Hz");
      d = ScreeningDecision::required;
      why = "n_T <= 1.2 n0: dynamic analysis including torsion (Fig. 6.9 [Vs]), not the route \"" + why + "\"";
    }
    r.decision = d;
    r.reason = std::move(why);
    return r;
  };
  const double V_kmh = in.max_line_speed_m_per_s * 3.6;
  const FrequencyAssessment fa = assess_first_frequency(in.span_m, in.n0_hz);
  const std::string where = "n0 = " + num(in.n0_hz) + " Hz is " + to_string(fa.position) + " of Fig. 6.10 [" +
                            num(fa.limits.lower_hz) + ", " + num(fa.limits.upper_hz) + "] Hz at L = " + num(in.span_m) + " m";
  if (!fa.limits.within_validity) r.path.push_back("L outside 4 … 100 m: Fig. 6.10 extrapolated");

  // Note 7 [M?]: n0 above the upper limit of Fig. 6.10 -> dynamic analysis required (6.4.6.1.1(7)).
  if (fa.position == FrequencyPosition::above_upper) {
    r.path.push_back(where);
    return done(ScreeningDecision::required, "n0 above the upper limit of Fig. 6.10 (Fig. 6.9 note 7 [M?])");
  }
  // Below the lower limit neither the static route with Φ nor Annex F's (v/n0)lim holds (both are drawn
  // for n0 within Fig. 6.10): dynamic analysis required, whatever the speed or continuity (issue 38: a
  // 40 m span below the lower limit passed the screening unnoticed).
  if (fa.position == FrequencyPosition::below_lower) {
    r.path.push_back(where);
    return done(ScreeningDecision::required,
                "n0 below the lower limit of Fig. 6.10: the static route with Φ and Annex F hold within the limits only "
                "(Fig. 6.9 [M?])");
  }

  if (V_kmh <= 200.0) {
    r.path.push_back("V = " + num(V_kmh) + " km/h <= 200 km/h");
    if (in.continuous) {
      r.path.push_back("continuous bridge");
      return done(ScreeningDecision::not_required,
                  "V <= 200 km/h and continuous bridge: static analysis with Φ and LM71 (Fig. 6.9 [M?])");
    }
    r.path.push_back(where);
    if (fa.position == FrequencyPosition::within)
      return done(ScreeningDecision::not_required,
                  "V <= 200 km/h and n0 within Fig. 6.10 (Fig. 6.9 note 6 [M?]); static analysis with Φ");
    // Otherwise: the simple-structure branch below.
  } else {
    r.path.push_back("V = " + num(V_kmh) + " km/h > 200 km/h");
    if (!in.simple_structure) {
      r.path.push_back("not a simple structure (Fig. 6.9 note 1)");
      return done(ScreeningDecision::required, "V > 200 km/h and not a simple structure (Fig. 6.9 [M?])");
    }
    r.path.push_back(where);
    // The branch "L >= 40 m with n0 within Fig. 6.10 -> not required" is recalled with uncertainty; it is
    // not used to answer "not required": we go on to the torsion / (v/n0)lim boxes instead.
  }

  if (in.continuous) {
    r.path.push_back("continuous bridge with V > 200 km/h or n0 outside Fig. 6.10");
    return done(ScreeningDecision::required, "continuous bridge outside the static branch (Fig. 6.9 [M?])");
  }
  if (!in.simple_structure) {
    r.path.push_back("not a simple structure (Fig. 6.9 note 1)");
    return done(ScreeningDecision::required, "n0 outside Fig. 6.10 and not a simple structure (Fig. 6.9 [M?])");
  }
  if (!in.torsion_frequency_hz) {
    r.path.push_back("n_T not given");
    return done(ScreeningDecision::cannot_decide, "the torsional frequency n_T is needed for the n_T > 1.2 n0 box");
  }
  const double nT = *in.torsion_frequency_hz;
  r.path.push_back("n_T = " + num(nT) + " Hz vs 1.2 n0 = " + num(1.2 * in.n0_hz) + " Hz");
  if (!(nT > 1.2 * in.n0_hz))
    return done(ScreeningDecision::required, "n_T <= 1.2 n0: dynamic analysis including torsion (Fig. 6.9 [Vs])");
  const double v_over_n0 = in.max_line_speed_m_per_s / in.n0_hz;
  if (!in.v_over_n0_limit_m) {
    r.path.push_back("(v/n0)lim not given");
    return done(ScreeningDecision::cannot_decide,
                "needs (v/n0)lim from EN 1991-2 Annex F Table F.1/F.2, whose values are not available [NF]; "
                "v/n0 = " +
                    num(v_over_n0) + " m");
  }
  r.path.push_back("v/n0 = " + num(v_over_n0) + " m vs (v/n0)lim = " + num(*in.v_over_n0_limit_m) + " m");
  if (v_over_n0 <= *in.v_over_n0_limit_m)
    return done(ScreeningDecision::not_required,
                "v/n0 <= (v/n0)lim (user value from Table F.1/F.2): use Φ; check fatigue with φ'dyn (Annex E/F)");
  return done(ScreeningDecision::required, "v/n0 > (v/n0)lim (Fig. 6.9 [M?])");
}

nlohmann::json to_json(const ScreeningResult& r) {
  return {{"decision", to_string(r.decision)},
          {"reason", r.reason},
          {"path", r.path},
          {"unverified", r.unverified},
          {"clause", r.clause}};
}

}  // namespace viaduct::eurocode
