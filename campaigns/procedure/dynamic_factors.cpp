#include "campaigns/procedure/dynamic_factors.hpp"

#include "campaigns/cases/case_metrics.hpp"
#include "engine/passage.hpp"
#include "engine/sparse_ldlt.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/speed_range.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace viaduct::campaigns {

using json = nlohmann::json;

// Issue 39 item 3: the supports' φ'dyn as the moment's, R_dyn / R_stat − 1 per speed, for the largest
// reaction (R_stat > 0) and for the smallest where the train's static one is an uplift (R_stat < 0: the
// same ratio of two negatives); null where a case failed or the static reaction is 0 (a simply supported
// deck's min: the dynamic min is then given as such, dynamic_min_N, outside Eq. (6.15)).
nlohmann::json supports_dynamic_factors_json(const std::vector<SupportDynamics>& supports) {
  json out = json::array();
  for (const SupportDynamics& d : supports) {
    json pmax = json::array(), pmin = json::array(), dmin = json::array();
    for (std::size_t v = 0; v < d.dynamic_max.size(); ++v) {
      const double mx = d.dynamic_max[v], mn = d.dynamic_min[v];
      pmax.push_back(std::isfinite(mx) && d.static_max_N > 0 ? json(mx / d.static_max_N - 1.0) : json());
      pmin.push_back(std::isfinite(mn) && d.static_min_N < 0 ? json(mn / d.static_min_N - 1.0) : json());
      dmin.push_back(std::isfinite(mn) ? json(mn) : json());
    }
    out.push_back({{"support", d.support},
                   {"x_m", d.x_m},
                   {"static_R_max_N", d.static_max_N},
                   {"static_R_min_N", d.static_min_N},
                   {"phi_dyn_R_max", pmax},
                   {"phi_dyn_R_min", pmin},
                   {"dynamic_R_min_N", dmin}});
  }
  return out;
}

// φ'dyn = max|y_dyn|/y_stat − 1 (EN 1991-2 6.4.6.5(3)) against speed, per train and section, from the
// modal envelope's peaks and each train's static peaks (issue 19: the report's dynamic factor curves).
nlohmann::json dynamic_factors_json(const std::string& group, const eurocode::EnvelopeResult& env) {
  nlohmann::json speeds = nlohmann::json::array();
  for (double v : env.speeds_m_per_s) speeds.push_back(eurocode::speed_kmh(v));
  nlohmann::json trains = nlohmann::json::array();
  for (std::size_t t = 0; t < env.train_names.size(); ++t) {
    nlohmann::json sections = nlohmann::json::array();
    const auto& stat = env.static_peaks.at(t);
    for (std::size_t k = 0; k < stat.size(); ++k) {
      nlohmann::json w = nlohmann::json::array(), m = nlohmann::json::array(), V = nlohmann::json::array();
      for (std::size_t v = 0; v < env.speeds_m_per_s.size(); ++v) {
        if (!env.has(static_cast<int>(t * env.speeds_m_per_s.size() + v))) {  // a failed case: null, as for FE groups
          w.push_back(nullptr);
          m.push_back(nullptr);
          V.push_back(nullptr);
          continue;
        }
        const eurocode::ModalSectionPeaks& pk = env.at(static_cast<int>(t), static_cast<int>(v), static_cast<int>(k));
        w.push_back(stat[k].max_abs_displacement_m > 0
                        ? nlohmann::json(pk.max_abs_displacement_m / stat[k].max_abs_displacement_m - 1.0)
                        : nlohmann::json());
        m.push_back(stat[k].max_abs_moment_Nm > 0 ? nlohmann::json(pk.max_abs_moment_Nm / stat[k].max_abs_moment_Nm - 1.0)
                                                  : nlohmann::json());
        // Issue 39 item 3: the shear's φ'dyn as the moment's (null where the stored case has no shear).
        V.push_back(stat[k].max_abs_shear_N > 0 && std::isfinite(pk.max_abs_shear_N)
                        ? nlohmann::json(pk.max_abs_shear_N / stat[k].max_abs_shear_N - 1.0)
                        : nlohmann::json());
      }
      sections.push_back({{"x_m", stat[k].x_m},
                          {"static_w_m", stat[k].max_abs_displacement_m},
                          {"static_M_Nm", stat[k].max_abs_moment_Nm},
                          {"static_V_N", stat[k].max_abs_shear_N},
                          {"phi_dyn_w", w},
                          {"phi_dyn_M", m},
                          {"phi_dyn_V", V}});
    }
    json tr = {{"train", env.train_names[t]}, {"sections", sections}};
    if (!env.static_supports.empty()) {
      std::vector<SupportDynamics> sd;
      for (std::size_t k = 0; k < env.static_supports[t].size(); ++k) {
        const eurocode::ModalSupportPeaks& st = env.static_supports[t][k];
        SupportDynamics d{static_cast<int>(k), st.x_m, st.max_reaction_N, st.min_reaction_N, {}, {}};
        for (std::size_t v = 0; v < env.speeds_m_per_s.size(); ++v) {
          const std::size_t c = t * env.speeds_m_per_s.size() + v;
          if (!env.has(static_cast<int>(c)) || env.support_cases[c].size() <= k) {
            d.dynamic_max.push_back(NAN), d.dynamic_min.push_back(NAN);
            continue;
          }
          d.dynamic_max.push_back(env.support_cases[c][k].max_reaction_N);
          d.dynamic_min.push_back(env.support_cases[c][k].min_reaction_N);
        }
        sd.push_back(std::move(d));
      }
      tr["supports"] = supports_dynamic_factors_json(sd);
    }
    trains.push_back(tr);
  }
  return {{"group", group}, {"speeds_kmh", speeds}, {"trains", trains}};
}

// A modal group's envelope from its stored cases (the case loop solved them; aggregation only reads):
// per (train, speed) the per-section maxima a_filtered_ms2, w_m and M_Nm that run_case stored from
// run_modal_passage, bit for bit; a case without a result (failed, or not run yet) is absent.
eurocode::EnvelopeResult stored_modal_envelope(const Prepared& p, const std::vector<Case>& cases,
                                               const std::vector<const CaseResult*>& by_index, int gi,
                                               const eurocode::EnvelopeOptions& eo) {
  return stored_modal_envelope(p, cases, by_index, gi, eo, *p.modal[static_cast<std::size_t>(gi)], p.campaign->outputs.sections_m,
                               true);
}

eurocode::EnvelopeResult stored_modal_envelope(const Prepared& p, const std::vector<Case>& cases,
                                               const std::vector<const CaseResult*>& by_index, int gi,
                                               const eurocode::EnvelopeOptions& eo, const eurocode::ModalBasis& basis,
                                               const std::vector<double>& stored_sections_m, bool with_supports,
                                               const std::vector<int>& stored_supports) {
  (void)p;  // the cases and their rows are all it reads
  const std::size_t nv = eo.speeds_m_per_s.size(), n = eo.trains.size() * nv;
  std::vector<std::vector<eurocode::ModalSectionPeaks>> peaks(n);
  std::vector<std::vector<eurocode::ModalSupportPeaks>> supports(with_supports ? n : 0);
  const std::vector<BridgeSupport> bearings = with_supports ? basis.model->supports() : std::vector<BridgeSupport>{};
  std::vector<char> present(n, 0);
  for (const Case& cs : cases) {
    const CaseResult* r = by_index[static_cast<std::size_t>(cs.index)];
    if (cs.group != gi || !r || r->status != "ok") continue;
    const std::size_t slot = static_cast<std::size_t>(cs.train) * nv + static_cast<std::size_t>(cs.speed);
    if (present[slot]) continue;  // one smooth case per train and speed
    auto value = [&](std::string_view metric, double x) {
      const std::string name = metric_name::at_section(metric, x);
      if (const auto v = stored_metric(r->metrics, name)) return *v;
      throw std::logic_error("stored modal case " + cs.key + " has no " + name);
    };
    for (std::size_t k = 0; k < stored_sections_m.size(); ++k) {
      const double x = stored_sections_m[k];
      eurocode::ModalSectionPeaks s;
      s.x_m = eo.run.sections_m.at(k);
      s.max_abs_acceleration_ms2 = value(metric_name::deck_acceleration, x);
      s.max_abs_displacement_m = value(metric_name::displacement, x);
      s.max_abs_moment_Nm = value(metric_name::bending_moment, x);
      // Issue 39 item 3: a store of before has no shear: NaN, no φ'dyn for it.
      s.max_abs_shear_N = stored_metric(r->metrics, metric_name::at_section(metric_name::shear, x)).value_or(NAN);
      peaks[slot].push_back(s);
    }
    for (std::size_t k = 0; k < bearings.size(); ++k) {
      // A viaduct's deck alone (issue 39): its support k is the chain's support stored_supports[k].
      const int stored = stored_supports.empty() ? static_cast<int>(k) : stored_supports.at(k);
      const auto mx = stored_metric(r->metrics, metric_name::at_support(metric_name::reaction_max, stored));
      const auto up = stored_metric(r->metrics, metric_name::at_support(metric_name::reaction_uplift, stored));
      if (!mx || !up) break;  // a store of before
      supports[slot].push_back({bearings[k].x_m, *mx, -*up});
    }
    present[slot] = 1;
  }
  const bool all_supports = with_supports && std::all_of(supports.begin(), supports.end(),
                                                         [&](const auto& s) { return s.empty() || s.size() == bearings.size(); });
  return eurocode::envelope_of_cases(basis, eo, std::move(peaks), std::move(present),
                                     all_supports ? std::move(supports) : decltype(supports){});
}

// The static peaks of a train's axle loads crept over an FE model (K u = f at lead positions 0.1 m apart,
// every position with an axle on the running beam): max |w| and max |M| of the deck at each section.
// Issue 39 item 3: max |V| (both sides, the shear probes of a static state) and each support's max and
// min reaction too.
struct StaticPeak {
  double w_m = 0.0, M_Nm = 0.0, V_N = 0.0;
};
struct StaticFePeaks {
  std::vector<StaticPeak> sections;
  std::vector<double> R_max_N, R_min_N;  // supports_of order
};
static StaticFePeaks fe_static_peaks(const StructureModel& model, const std::vector<Axle>& axles,
                                     const std::vector<double>& sections_m) {
  LdltFactor stiffness(model.stiffness(), FillOrdering::amd, "static peaks: K");
  std::vector<DofCombination> w;
  std::vector<DeckForceProbe> shear, reaction;
  for (double x : sections_m) {
    w.push_back(beam_field_at(model.bridge_beam(), x, BeamField::displacement));
    shear.push_back(model.shear_probe(x, true));
    shear.push_back(model.shear_probe(x, false));
  }
  for (int k = 0; k < static_cast<int>(model.supports().size()); ++k) reaction.push_back(model.reaction_probe(k));
  StaticFePeaks out;
  out.R_max_N.assign(reaction.size(), 0.0);
  out.R_min_N.assign(reaction.size(), 0.0);
  std::vector<LocatedLoad> loads;
  std::vector<StaticPeak>& peak = out.sections;
  peak.resize(sections_m.size());
  double last = 0.0;
  for (const Axle& a : axles) last = std::max(last, a.offset_m);
  const BeamMesh& rail = model.running_beam();
  constexpr double step_m = 0.1;  // the peak of a piecewise-cubic influence sum: (0.1 m / L)² off at most
  Eigen::VectorXd f(model.n_dofs()), u(model.n_dofs());
  const int n = static_cast<int>(std::ceil((rail.x_end() - rail.x_begin() + last) / step_m));
  for (int i = 0; i <= n; ++i) {
    f.setZero();
    add_axle_loads(model, axles, rail.x_begin() + i * step_m, f);
    stiffness.solve(f, u);
    loads.clear();  // a bare deck carries the axles itself, a track's deck its springs (in the probes)
    if (!model.has_track())
      for (const Axle& a : axles)
        if (const LocatedLoad l = locate_load(model.bridge_beam(), rail.x_begin() + i * step_m - a.offset_m, a.load_N);
            l.element >= 0)
          loads.push_back(l);
    auto force = [&](const DeckForceProbe& p) { return p.evaluate_static(u) + load_share(p, loads); };
    for (std::size_t k = 0; k < sections_m.size(); ++k) {
      peak[k].w_m = std::max(peak[k].w_m, std::abs(w[k].evaluate(u)));
      peak[k].M_Nm = std::max(peak[k].M_Nm, std::abs(model.bridge_moment(u, sections_m[k])));
      peak[k].V_N = std::max({peak[k].V_N, std::abs(force(shear[2 * k])), std::abs(force(shear[2 * k + 1]))});
    }
    for (std::size_t k = 0; k < reaction.size(); ++k) {
      const double r = force(reaction[k]);
      out.R_max_N[k] = std::max(out.R_max_N[k], r);
      out.R_min_N[k] = std::min(out.R_min_N[k], r);
    }
  }
  return out;
}

namespace {
// A deck's Eq. (6.15) reference: LM71 on it (with the track's mass), its Φ (L_Φ) and n0 — the bridge's own on
// one deck; on a viaduct each deck alone (issue 39), its sections along the line.
struct DeckReference {
  std::unique_ptr<StructureModel> alone;  // a viaduct's deck (its basis points at it)
  eurocode::ModalBasis basis;
  eurocode::DesignCheckInput in;
  std::optional<eurocode::Verdict> best[2];
};
}  // namespace

// An FE group's dynamic factors φ'dyn per train, section and speed (summary.json "dynamic_factors"), and
// its Eq. (6.15) verdicts (EN 1991-2 6.4.6.5, status info) from them, as a modal group's design_checks
// gives: (1 + φ'dyn + φ''/2)·S_train against Φ·S_LM71 (LM71 on the deck with the track's mass), the
// section, train and speed of highest utilisation, for displacement and bending moment. A viaduct (issue
// 39): the train's static reference over the whole chain as on one deck, the rest per deck (its LM71, Φ and
// n0 alone; verdicts "<group>/deck<d>/dynamic_factor_eq_6_15_*", entry "deck_n0_hz", each section's "deck").
json fe_dynamic_factors_json(const Prepared& p, std::size_t gi, const json& cells, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[gi];
  eurocode::ModalBasisOptions bo;
  bo.damping_ratio = 0.0;
  const std::vector<DeckExtent> decks = deck_extents(c.bridge);
  const bool viaduct = decks.size() > 1;
  std::vector<DeckReference> ref(decks.size());
  std::vector<eurocode::StaticPeaks> lm71(c.outputs.sections_m.size());
  for (std::size_t d = 0; d < decks.size(); ++d) {
    DeckReference& r = ref[d];
    if (viaduct)
      r.alone = std::make_unique<StructureModel>(
          StructureModel::build(deck_alone(p.bare_of(g.variant).bridge_input(), static_cast<int>(d)), std::nullopt));
    r.basis = eurocode::build_modal_basis(viaduct ? *r.alone : p.bare_of(g.variant), bo);
    r.in = viaduct ? deck_check_input(c, static_cast<int>(d)) : design_check_input(c);
    std::vector<double> local;
    std::vector<std::size_t> at;
    for (std::size_t k = 0; k < c.outputs.sections_m.size(); ++k)
      if (!viaduct || deck_of(c.bridge, c.outputs.sections_m[k]) == static_cast<int>(d))
        local.push_back(c.outputs.sections_m[k] - decks[d].x_begin_m), at.push_back(k);
    if (local.empty()) continue;
    const auto peaks = eurocode::lm71_static_peaks(r.basis, local, r.in.lm71_alpha, r.in.static_step_m);
    for (std::size_t j = 0; j < at.size(); ++j) lm71[at[j]] = peaks[j];
  }
  auto consider = [&](int which, double phi_dyn, double stat, double lm, double v, const std::string& train, double x) {
    if (!(stat > 0) || !(lm > 0)) return;
    DeckReference& r = ref[static_cast<std::size_t>(viaduct ? deck_of(c.bridge, x) : 0)];
    eurocode::Verdict vd = eurocode::eq_6_15_candidate(which == 1, phi_dyn, stat, lm, r.basis.n0_hz, {train, v, x}, r.in);
    if (!r.best[which] || vd.utilisation > r.best[which]->utilisation) r.best[which] = std::move(vd);
  };
  std::string band;
  for (const auto& cell : cells)
    if (cell["group"] == g.name && (band.empty() || cell["band"] == "smooth")) band = cell["band"].get<std::string>();
  json speeds = json::array();
  for (double v : g.speeds_m_per_s) speeds.push_back(eurocode::speed_kmh(v));
  json trains = json::array();
  for (std::size_t ti = 0; ti < g.trains.size(); ++ti) {
    const TrainEntry& t = g.trains[ti];
    // An interaction train's static loads are its wheels' (the multibody model's static contact forces).
    std::vector<Axle> axles = t.axles;
    if (const TrainModel* mb = p.multibody[gi][ti].get(); axles.empty() && mb)
      for (const Wheel& w : mb->wheels()) axles.push_back({w.offset_m, w.static_load_N});
    const StaticFePeaks fe_stat = fe_static_peaks(p.fe_of(g), axles, c.outputs.sections_m);
    const std::vector<StaticPeak>& stat = fe_stat.sections;
    json sections = json::array();
    for (std::size_t k = 0; k < stat.size(); ++k) {
      const std::string wk = metric_name::at_section(metric_name::displacement, c.outputs.sections_m[k]);
      const std::string mk = metric_name::at_section(metric_name::bending_moment, c.outputs.sections_m[k]);
      const std::string vk = metric_name::at_section(metric_name::shear, c.outputs.sections_m[k]);
      json w = json::array(), m = json::array(), V = json::array();
      for (const auto& v : speeds) {
        json dw, dm, dv;  // null where the cell is missing (a failed case)
        for (const auto& cell : cells)
          if (cell["group"] == g.name && cell["train"] == t.name && cell["band"] == band && cell["speed_kmh"] == v) {
            const json& mt = cell["metrics"];
            if (mt.contains(wk) && stat[k].w_m > 0) dw = mt[wk]["statistic"].get<double>() / stat[k].w_m - 1.0;
            if (mt.contains(mk) && stat[k].M_Nm > 0) dm = mt[mk]["statistic"].get<double>() / stat[k].M_Nm - 1.0;
            if (mt.contains(vk) && stat[k].V_N > 0) dv = mt[vk]["statistic"].get<double>() / stat[k].V_N - 1.0;
            const std::string where = g.name + "/" + t.name + "/" + band;
            if (dw.is_number())
              consider(0, dw.get<double>(), stat[k].w_m, lm71[k].max_abs_displacement_m, v.get<double>() / 3.6, where,
                       c.outputs.sections_m[k]);
            if (dm.is_number())
              consider(1, dm.get<double>(), stat[k].M_Nm, lm71[k].max_abs_moment_Nm, v.get<double>() / 3.6, where,
                       c.outputs.sections_m[k]);
          }
        w.push_back(dw);
        m.push_back(dm);
        V.push_back(dv);
      }
      sections.push_back({{"x_m", c.outputs.sections_m[k]},
                          {"static_w_m", stat[k].w_m},
                          {"static_M_Nm", stat[k].M_Nm},
                          {"static_V_N", stat[k].V_N},
                          {"phi_dyn_w", w},
                          {"phi_dyn_M", m},
                          {"phi_dyn_V", V}});
    }
    // Issue 39 item 3: each support's reactions, the cell's statistic of the max, its min over realisations.
    std::vector<SupportDynamics> sd;
    const std::vector<BridgeSupport>& bearings = p.fe_of(g).supports();
    for (std::size_t k = 0; k < bearings.size(); ++k) {
      SupportDynamics d{static_cast<int>(k), bearings[k].x_m, fe_stat.R_max_N[k], fe_stat.R_min_N[k], {}, {}};
      const std::string xk = metric_name::at_support(metric_name::reaction_max, static_cast<int>(k));
      const std::string nk = metric_name::at_support(metric_name::reaction_uplift, static_cast<int>(k));
      for (const auto& v : speeds) {
        double mx = NAN, mn = NAN;
        for (const auto& cell : cells)
          if (cell["group"] == g.name && cell["train"] == t.name && cell["band"] == band && cell["speed_kmh"] == v) {
            const json& mt = cell["metrics"];
            if (mt.contains(xk)) mx = mt[xk]["statistic"].get<double>();
            if (mt.contains(nk)) mn = -mt[nk]["statistic"].get<double>();
          }
        d.dynamic_max.push_back(mx);
        d.dynamic_min.push_back(mn);
      }
      sd.push_back(std::move(d));
    }
    trains.push_back({{"train", t.name}, {"sections", sections}, {"supports", supports_dynamic_factors_json(sd)}});
  }
  json deck_n0 = json::array();
  for (std::size_t d = 0; d < ref.size(); ++d) {
    deck_n0.push_back(ref[d].basis.n0_hz);
    for (int which = 0; which < 2; ++which) {
      std::optional<eurocode::Verdict>& best = ref[d].best[which];
      if (!best) continue;
      best->id = g.name + (viaduct ? "/deck" + std::to_string(d + 1) : std::string()) + "/dynamic_factor_eq_6_15" +
                 (which == 0 ? "_displacement" : "_moment");
      if (has_bounds(c) && best->governing) best->governing->variant = c.variants[static_cast<std::size_t>(g.variant)].name;
      best->note += std::string("; FE group: φ'dyn from the ") +
                    (band == "smooth" ? "smooth rail" : "band " + band + "'s statistic") +
                    " over the FE static effect of its axles, LM71 on the deck with the track's mass";
      if (viaduct)
        best->note += "; deck " + std::to_string(d + 1) +
                      " in the chain (the train's static effect over the whole chain's FE model), LM71 on the deck alone, "
                      "L_Phi = " +
                      label(ref[d].in.determinant_length_m) + " m (its longest span), n0 = " + label(ref[d].basis.n0_hz) +
                      " Hz (the deck alone)";
      verdicts.push_back(std::move(*best));
    }
  }
  if (viaduct)
    for (json& t : trains)
      for (json& s : t["sections"]) s["deck"] = deck_of(c.bridge, s["x_m"].get<double>()) + 1;
  json out = {{"group", g.name},
              {"band", band},
              {"static", "the train's axle loads crept over the FE model, 0.1 m apart"},
              {"speeds_kmh", speeds},
              {"trains", trains}};
  if (viaduct) out["deck_n0_hz"] = deck_n0;  // each deck's φ'' in the design load effects (issue 39)
  else out["n0_hz"] = ref[0].basis.n0_hz;    // the φ'' of the design load effects (issue 39)
  return out;
}

// A deck's own Φ (EN 1991-2 6.4.5.2, Eq. 6.4 / 6.5) with L_Φ its longest span (Table 6.2: a simply supported
// deck's span; a continuous deck's as the single-deck default), and the deck's own check input.
eurocode::DesignCheckInput deck_check_input(const Campaign& c, int d) {
  eurocode::DesignCheckInput in = design_check_input(c);
  const BridgeInput one = deck_alone(c.bridge, d);
  in.determinant_length_m = *std::max_element(one.spans_m.begin(), one.spans_m.end());
  return in;
}

eurocode::DesignCheckInput design_check_input(const Campaign& c) {
  eurocode::DesignCheckInput ci;
  ci.track = c.checks.deck;
  ci.determinant_length_m = c.checks.determinant_length_m;
  ci.maintenance = c.checks.maintenance;
  ci.lm71_alpha = c.checks.lm71_alpha;
  ci.limits = c.checks.limits;
  return ci;
}

}  // namespace viaduct::campaigns
