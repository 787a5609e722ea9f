#include "campaigns/procedure/verdicts.hpp"

#include "campaigns/procedure/deck_twist.hpp"
#include "campaigns/procedure/design_load_effects.hpp"
#include "campaigns/procedure/dynamic_factors.hpp"
#include "campaigns/procedure/guards.hpp"
#include "campaigns/procedure/lateral_verdicts.hpp"
#include "campaigns/cases/case_metrics.hpp"
#include "engine/passage.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/structure.hpp"
#include "eurocode/modal_solver.hpp"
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

namespace {

// A governing cell as the verdict names it: group/train/band, speed, section or vehicle (its role),
// the realisations that lost contact, the bridge variant.
eurocode::GoverningCase governing_case(const Prepared& p, const Governing& gv) {
  const Campaign& c = *p.campaign;
  eurocode::GoverningCase gc;
  const TrainGroup& g = c.groups[gv.group];
  gc.train = g.name + "/" + g.trains[gv.train].name + "/" +
             (gv.band < 0 ? std::string("smooth") : c.irregularities.band_sets[gv.band].name);
  gc.speed_m_per_s = g.speeds_m_per_s[gv.speed];
  if (const auto x = parse_metric_name(gv.metric).x_m) gc.x_m = x;
  if (const int veh = metric_vehicle(gv.metric); veh >= 0) {
    gc.vehicle = veh;
    const TrainModel* mb = p.multibody[gv.group][gv.train].get();
    if (mb) gc.vehicle_role = to_string(mb->vehicles().at(static_cast<std::size_t>(veh)).role);
  }
  gc.contact_loss_cases = gv.contact_loss_cases;
  if (has_bounds(c)) gc.variant = c.variants[static_cast<std::size_t>(g.variant)].name;
  if (c.bridge.has_torsion()) {  // issue 40: the loaded track, and the one read (the loaded one unless named)
    gc.loaded_track = g.loaded_track;
    gc.track = parse_metric_name(gv.metric).track.value_or(g.loaded_track);
  }
  return gc;
}

// A governing cell where wheels left the rail: the value holds, but the verdict says so (the contact
// model then carries a tensile force the real wheel cannot, docs/interaction.md).
void flag_contact_loss(eurocode::Verdict& v) {
  if (v.governing && v.governing->contact_loss_cases > 0)
    v.note += "; WARNING: " + std::to_string(v.governing->contact_loss_cases) +
              " realisation(s) of the governing case lost wheel-rail contact (contact_loss_cases)";
}

// The deck acceleration over every group (EN 1990 A2.4.4.2.1).
// A fractile p over the rail realisations is estimated only from R ≥ 1/(1 − p) of them (20 for p95: one
// realisation's value stood for the p95 of ICE 2 at 168 km/h, 14 % below the p95 of 20); with fewer it is
// interpolated among the largest — said on the verdicts the statistic feeds, and warned (summarise).
// "" when the campaign has no random band set in an interaction group, or enough realisations.
}  // namespace

std::string realisations_note(const Campaign& c) {
  // (public: summarise warns with it)
  const Statistic& st = c.checks.statistic;
  const bool random = c.irregularities.has_random() && std::any_of(c.groups.begin(), c.groups.end(), [](const TrainGroup& g) {
                        return g.uses_irregularities() && g.realisation < 0;
                      });
  if (!random || st.kind != Statistic::Kind::percentile || !(st.value > 50.0 && st.value < 100.0)) return "";
  const double need = std::ceil(1.0 / (1.0 - st.value / 100.0) - 1e-9);
  if (c.irregularities.realisations >= need) return "";
  return "the " + st.name + " over " + std::to_string(c.irregularities.realisations) +
         " rail realisations (irregularities.realisations) is interpolated among the largest, not an estimate of the "
         "fractile: it needs at least 1/(1 - p) = " +
         std::to_string(static_cast<int>(need)) + " of them";
}

namespace {

eurocode::Verdict deck_acceleration_verdict(const Prepared& p, const CellReduction& r) {
  const Campaign& c = *p.campaign;
  if (!r.gov_all.found()) {
    // Every campaign records deck accelerations: no governing value means none was finite — said, not
    // dropped (a "mean+infstd" statistic once removed the verdict silently, issue 18).
    eurocode::Verdict v = eurocode::check_deck_acceleration(0.0, c.checks.deck, std::nullopt, c.checks.limits);
    v.status = eurocode::CheckStatus::incomplete;
    v.has_value = false;
    v.note = "no finite deck acceleration statistic among the cases: the check could not be made";
    return v;
  }
  eurocode::Verdict v =
      eurocode::check_deck_acceleration(r.gov_all.value, c.checks.deck, governing_case(p, r.gov_all), c.checks.limits);
  v.note += (v.note.empty() ? "" : "; ") + std::string("statistic ") + c.checks.statistic.name +
            " over realisations; FE accelerations band-limited (all kept up to 1.2 x, removed from 1.5 x the cut-off) " +
            label(p.acceleration_cutoff_hz) + " Hz" +
            (has_bounds(c) ? std::string(" (nominal bridge; each bound at its own, summary.json bounds)") : std::string()) +
            ", modal ones truncated at the modal cut-off";
  if (const std::string rn = realisations_note(c); !rn.empty()) v.note += "; " + rn;
  // A viaduct (issue 39): the max over every deck's sections; the governing section's deck named.
  if (c.bridge.n_decks() > 1 && v.governing && v.governing->x_m)
    v.note += "; viaduct of " + std::to_string(c.bridge.n_decks()) +
              " decks, the whole chain in each FE case, each deck alone in a modal one: governs on deck " +
              std::to_string(deck_of(c.bridge, *v.governing->x_m) + 1);
  // A deck with torsion (issue 40): every track loaded in turn, each read under every track; the governing one named.
  if (v.governing && v.governing->track) {
    const std::vector<double> e = track_eccentricities_m(c);
    v.note += "; deck with torsion: " + std::to_string(e.size()) +
              " track(s) loaded one at a time (EN 1991-2 6.4.6), the acceleration w + e·φ read under every track: governs "
              "under track " +
              std::to_string(*v.governing->track) + " (e = " + label(e[static_cast<std::size_t>(*v.governing->track)]) +
              " m) with track " + std::to_string(*v.governing->loaded_track) +
              " loaded (e = " + label(e[static_cast<std::size_t>(*v.governing->loaded_track)]) + " m)" +
              (v.governing->x_m ? " at x = " + label(*v.governing->x_m) + " m" : std::string()) +
              "; the deck edges' accelerations are recorded (a_edge_filtered_ms2), not checked";
  }
  flag_contact_loss(v);
  // A span without a section in its middle half was not looked at (a 30 + 12 m deck checked on the 12 m
  // span alone read 1.10 m/s² where its 30 m span reaches 3.70): never a pass.
  if (const std::vector<int> unseen = spans_without_middle_section(c);
      !unseen.empty() && v.status == eurocode::CheckStatus::pass) {
    v.status = eurocode::CheckStatus::incomplete;
    std::string list;
    for (int i : unseen) list += (list.empty() ? "" : ", ") + std::to_string(i + 1);
    v.note += "; no deck section in the middle half of span " + list + " (outputs.sections_m): the deck acceleration of " +
              (unseen.size() > 1 ? "those spans" : "that span") + " was not checked";
  }
  // A mode of the deck on its bearings that the sections do not see: its acceleration was not checked.
  if (const auto unseen = unseen_bearing_modes(p); !unseen.empty() && v.status == eurocode::CheckStatus::pass) {
    v.status = eurocode::CheckStatus::incomplete;
    v.note += "; mode " + std::to_string(unseen.front().mode) + " (" + label(unseen.front().frequency_hz) +
              " Hz) peaks over the elastic bearing at x = " + label(unseen.front().x_m) +
              " m, which no section sees (warnings): the deck acceleration there was not checked";
  }
  // FE modes the Rayleigh fit over-damps below the cut-off under-read the FE groups' accelerations.
  if (const auto over = rayleigh_overdamped_modes(p); !over.empty() && v.status == eurocode::CheckStatus::pass) {
    v.status = eurocode::CheckStatus::incomplete;
    v.note += "; the FE model's Rayleigh damping gives mode " + std::to_string(over.front().mode) + " (" +
              label(over.front().frequency_hz) + " Hz) ζ = " + label(100 * over.front().damping_ratio) + " % for " +
              label(100 * over.front().target_ratio) + " % (warnings): the FE deck accelerations are under-read";
  }
  // A modal group truncated below the EN cut-off (a study's choice) leaves the check unmade: never a pass.
  for (const TrainGroup& g : c.groups)
    if (g.solver == GroupSolver::modal && !g.modal.below_en_cutoff.empty() && v.status == eurocode::CheckStatus::pass) {
      v.status = eurocode::CheckStatus::incomplete;
      v.note += "; group \"" + g.base_name + "\": " + g.modal.below_en_cutoff +
                ": its deck accelerations miss modes the check must keep — not a compliance check";
      break;
    }
  return v;
}

// Passenger comfort (EN 1990 A2.4.4.3) where car bodies are recorded; configured (an interaction group)
// but without a recorded passenger vehicle: not checked, said (and warned), not dropped.
// The passenger vehicles of the interaction trains that outputs.vehicles leaves unrecorded, per train
// ("Eurostar: 2, 3, …"; "" when every one is recorded): EN 1990 A2.4.4.3 holds b_v in every coach.
std::string unrecorded_passengers(const Prepared& p) {
  const Campaign& c = *p.campaign;
  if (!c.outputs.vehicles) return "";
  std::set<std::string> seen;
  std::string out;
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi)
    for (std::size_t ti = 0; ti < c.groups[gi].trains.size(); ++ti) {
      const TrainModel* mb = p.multibody[gi][ti].get();
      if (!mb || c.groups[gi].solver != GroupSolver::interaction || !seen.insert(c.groups[gi].trains[ti].name).second) continue;
      std::string list;
      for (std::size_t k = 0; k < mb->vehicles().size(); ++k)
        if (mb->vehicles()[k].role == VehicleRole::passenger &&
            std::find(c.outputs.vehicles->begin(), c.outputs.vehicles->end(), static_cast<int>(k)) == c.outputs.vehicles->end())
          list += (list.empty() ? "" : ", ") + std::to_string(k);
      if (!list.empty()) out += (out.empty() ? "" : "; ") + c.groups[gi].trains[ti].name + ": " + list;
    }
  return out;
}

std::optional<eurocode::Verdict> comfort_verdict(const Prepared& p, const CellReduction& r, json& j) {
  const Campaign& c = *p.campaign;
  const std::string unrecorded = unrecorded_passengers(p);
  if (r.comfort.found()) {
    eurocode::Verdict v =
        eurocode::check_passenger_comfort(r.comfort.value, c.checks.comfort, governing_case(p, r.comfort), c.checks.limits);
    v.note += (v.note.empty() ? "" : "; ") + std::string("statistic ") + c.checks.statistic.name + ", " + r.comfort.metric +
              " (passenger vehicles only)";
    if (const std::string rn = realisations_note(c); !rn.empty()) v.note += "; " + rn;
    flag_contact_loss(v);
    // A subset of the coaches is no pass (Eurostar's cars 0, 1, 18, 19 read 0.17 m/s² where car 8 reaches 1.11).
    if (!unrecorded.empty() && v.status == eurocode::CheckStatus::pass) {
      v.status = eurocode::CheckStatus::incomplete;
      v.note += "; passenger vehicles not recorded (outputs.vehicles), comfort not checked in them: " + unrecorded;
      j["warnings"].push_back({{"scope", "passenger_comfort"},
                               {"message", "/outputs/vehicles leaves passenger vehicles unrecorded (" + unrecorded +
                                               "): comfort is checked in every coach (EN 1990 A2.4.4.3)"}});
    }
    return v;
  }
  // Configured wherever a group runs the interaction solver (car bodies exist): not checked, with the
  // reason, when none is recorded (outputs.vehicles empty) or none is a passenger vehicle.
  const bool interaction =
      std::any_of(c.groups.begin(), c.groups.end(), [](const TrainGroup& g) { return g.solver == GroupSolver::interaction; });
  eurocode::Verdict v;
  v.id = "passenger_comfort";
  v.quantity = "peak vertical car-body acceleration b_v (passenger vehicles)";
  v.unit = "m/s^2";
  v.clause = "EN 1990 A2.4.4.3, Table A2.9";
  // Passenger vehicles exist but none is recorded: the check was not made (incomplete, no pass); trains
  // without a passenger vehicle (power cars, freight) have no comfort check (not_checked).
  v.status = unrecorded.empty() ? eurocode::CheckStatus::not_checked : eurocode::CheckStatus::incomplete;
  v.has_value = false;
  v.limit = eurocode::comfort_limit(c.checks.comfort, c.checks.limits).value;
  v.limit_unverified = false;
  v.limit_source = eurocode::comfort_limit(c.checks.comfort, c.checks.limits).source;
  if (!r.comfort_columns && !interaction) {
    // No car body anywhere: comfort (a configured check of every campaign) is reported as not made.
    v.status = eurocode::CheckStatus::not_checked;
    v.note =
        "no group runs the interaction solver (no car body): comfort is not checked; the deflection route of EN 1990 "
        "A2.4.4.3.2 (Fig. A2.3) is not implemented";
    return v;
  }
  v.note = !unrecorded.empty() ? std::string(r.comfort_columns ? "no passenger vehicle among the recorded car bodies"
                                                               : "no car body recorded (outputs.vehicles is empty)") +
                                     ": comfort not checked in the passenger vehicles " + unrecorded + " (outputs.vehicles)"
           : r.comfort_columns ? "no passenger vehicle among the recorded car bodies (the vehicles' role): comfort not checked"
                               : "no car body recorded: comfort not checked";
  j["warnings"].push_back({{"scope", "passenger_comfort"}, {"message", v.note}});
  return v;
}

// Without a line speed nothing tells whether the speeds analysed reach the maximum design speed: the check
// is not made (not_checked, with a warning that says up to which speed the other verdicts hold). One speed
// of 100 km/h passed a bridge whose HSLM-A1 resonance at 162 km/h reads 4.97 m/s² (sixth review).
eurocode::Verdict speed_range_not_checked(const Campaign& c, json& j) {
  double top = 0.0;
  for (const TrainGroup& g : c.groups)
    if (!g.speeds_m_per_s.empty()) top = std::max(top, g.speeds_m_per_s.back());
  eurocode::Verdict v;
  v.id = "speed_range";
  v.quantity = "highest speed analysed vs the maximum design speed (1.2 x maximum line speed)";
  v.unit = "km/h";
  v.value = top * 3.6;
  v.has_value = top > 0;
  v.clause = "EN 1991-2 6.4.6.2(1)";
  v.limit_unverified = false;
  v.limit_source = "EN 1991-2 6.4.6.2(1): maximum design speed = 1.2 x maximum line speed [Vs]";
  v.status = eurocode::CheckStatus::not_checked;
  v.note =
      "no checks.line_speed_kmh: whether the speeds reach 1.2 x the line's maximum speed is not checked; the other "
      "verdicts hold for speeds up to " +
      label(top * 3.6) + " km/h only";
  j["warnings"].push_back({{"scope", "speed_range"}, {"message", v.note}});
  return v;
}

// With a line speed (checks.line_speed_kmh, else a {"eurocode": …} range's max_line_speed_kmh): does every
// train group's highest speed reach its maximum design speed (EN 1991-2 6.4.6.2(1))? A group on several
// bridge variants or uncertain runs counts once. (A range of 1.0 × its own line speed was a pass.)
std::optional<eurocode::Verdict> speed_range_verdict(const Campaign& c, json& j) {
  const std::optional<double> line = c.checks.line_speed_m_per_s ? c.checks.line_speed_m_per_s : c.speeds_line_speed_m_per_s;
  if (!line) return speed_range_not_checked(c, j);
  std::vector<eurocode::GroupSpeeds> groups;
  std::map<int, std::size_t> of_source;  // the campaign file's group → its entry
  for (const TrainGroup& g : c.groups) {
    if (g.speeds_m_per_s.empty()) continue;
    const auto [it, fresh] = of_source.try_emplace(g.source_index, groups.size());
    if (fresh) groups.push_back({g.base_name, 0.0, g.permitted_speed_m_per_s});
    double& top = groups[it->second].highest_speed_m_per_s;
    top = std::max(top, g.speeds_m_per_s.back());
  }
  if (groups.empty()) return std::nullopt;  // no group with speeds: nothing was analysed (the campaign's own error)
  return eurocode::check_speed_coverage(groups, *line);
}

void lm71_bridge_checks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts);
void lm71_viaduct_checks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts);
void single_deck_end_displacement_checks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts);
json viaduct_modal_group_checks(const Prepared& p, const std::vector<Case>& cases, const std::vector<const CaseResult*>& by_index,
                                std::size_t gi, std::vector<eurocode::Verdict>& verdicts);

// Each nominal modal group's checks from its stored envelope (EN 1991-2 6.4.6 and EN 1990 A2.4.4.2:
// eurocode::design_checks), and every FE group's dynamic factors (summary.json "dynamic_factors").
void group_checks(const Prepared& p, const std::vector<Case>& cases, const std::vector<const CaseResult*>& by_index, json& j,
                  std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi) {
    if (!p.modal[gi] || c.groups[gi].run >= 0) continue;
    const TrainGroup& g = c.groups[gi];
    if (c.bridge.n_decks() > 1) {  // a viaduct's modal group: each deck alone (issue 39)
      j["dynamic_factors"].push_back(viaduct_modal_group_checks(p, cases, by_index, gi, verdicts));
      continue;
    }
    eurocode::EnvelopeOptions eo;
    for (const auto& t : g.trains) eo.trains.push_back({t.name, t.axles});
    eo.speeds_m_per_s = g.speeds_m_per_s;
    eo.run = modal_run_options(c, g);
    const eurocode::EnvelopeResult env = stored_modal_envelope(p, cases, by_index, static_cast<int>(gi), eo);
    j["dynamic_factors"].push_back(dynamic_factors_json(g.name, env));
    j["dynamic_factors"].back()["n0_hz"] = p.modal[gi]->n0_hz;  // the φ'' of the design load effects
    for (auto v : eurocode::design_checks(*p.modal[gi], env, design_check_input(c))) {
      // The deck acceleration is checked over every group (deck_acceleration_verdict); the planar-model
      // entries come once (campaign_verdicts).
      if (v.id == "deck_acceleration" || v.status == eurocode::CheckStatus::not_checkable_in_planar_model) continue;
      v.id = g.name + "/" + v.id;
      if (has_bounds(c) && v.governing) v.governing->variant = c.variants[static_cast<std::size_t>(g.variant)].name;
      verdicts.push_back(v);
    }
  }
  // A viaduct's FE groups: φ'dyn and Eq. (6.15) per deck (issue 39, fe_dynamic_factors_json).
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi)
    if (!p.modal[gi] && !c.groups[gi].speeds_m_per_s.empty() && c.groups[gi].run < 0)
      j["dynamic_factors"].push_back(fe_dynamic_factors_json(p, gi, j["cells"], verdicts));
  if (c.bridge.n_decks() > 1) lm71_viaduct_checks(p, verdicts);  // a viaduct (issue 39): the static checks per deck and joint
  else {
    lm71_bridge_checks(p, verdicts);
    single_deck_end_displacement_checks(p, verdicts);  // issue 39: where the deck ends move
  }
  j["design_load_effects"] = design_load_effects_json(p, j["dynamic_factors"]);  // issue 39: Eq. (6.15) per section
}

// A viaduct's modal group (issue 39): its cases ran each deck alone (eurocode::build_deck_modal_basis), so
// its φ'dyn and Eq. (6.15) are each deck's, from the deck's stored sections, its own basis (static reference,
// n0) and its own Φ (deck_check_input): ids "<group>/deck<d>/dynamic_factor_eq_6_15_*", x along the line.
// Its L/600 and abutment rotations are the bridge's per deck (lm71_viaduct_checks), its deck acceleration
// the campaign's over every group. Returns the group's summary.json "dynamic_factors" entry, every deck's
// sections in it.
json viaduct_modal_group_checks(const Prepared& p, const std::vector<Case>& cases, const std::vector<const CaseResult*>& by_index,
                                std::size_t gi, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[gi];
  const std::vector<DeckExtent> decks = deck_extents(c.bridge);
  eurocode::ModalBasisOptions bo;
  bo.cutoff_hz = g.modal.cutoff_hz;
  bo.n_modes = g.modal.n_modes;
  bo.damping_ratio = g.modal.damping_ratio;
  bo.deck_damping_ratios = g.modal.deck_damping_ratios;
  json entry;
  json deck_n0 = json::array();  // each deck's n0, its φ'' in design_load_effects (null: a deck without sections)
  const std::vector<BridgeSupport> chain_supports = supports_of(c.bridge);
  for (int d = 0; d < static_cast<int>(decks.size()); ++d) {
    const DeckExtent& e = decks[static_cast<std::size_t>(d)];
    deck_n0.push_back(nullptr);
    std::vector<double> line, local;
    for (double x : c.outputs.sections_m)
      if (x >= e.x_begin_m - 1e-9 && x <= e.x_end_m + 1e-9) line.push_back(x), local.push_back(x - e.x_begin_m);
    if (line.empty()) continue;  // lm71_viaduct_checks says the deck has no section
    // The group's own bridge variant (a bound) and loaded track, as its cases ran.
    const StructureModel model =
        StructureModel::build(deck_alone(modal_track_bridge(c, g.variant, g.loaded_track), d), std::nullopt);
    const eurocode::ModalBasis basis = eurocode::build_modal_basis(model, bo);
    deck_n0.back() = basis.n0_hz;
    eurocode::EnvelopeOptions eo;
    for (const auto& t : g.trains) eo.trains.push_back({t.name, t.axles});
    eo.speeds_m_per_s = g.speeds_m_per_s;
    eo.run = modal_run_options(c, g);
    eo.run.sections_m = local;
    // The deck's supports in the chain's supports_of order (the cases stored every support of the chain).
    std::vector<int> stored_supports;
    for (const BridgeSupport& s : model.supports()) {
      const auto at = std::find_if(chain_supports.begin(), chain_supports.end(), [&](const BridgeSupport& b) {
        return std::abs(b.x_m - (s.x_m + e.x_begin_m)) <= 1e-6 * std::max(1.0, e.x_end_m);
      });
      stored_supports.push_back(at == chain_supports.end() ? -1 : static_cast<int>(at - chain_supports.begin()));
    }
    const eurocode::EnvelopeResult env =
        stored_modal_envelope(p, cases, by_index, static_cast<int>(gi), eo, basis, line, true, stored_supports);
    const eurocode::DesignCheckInput in = deck_check_input(c, d);
    const std::string deck = "deck" + std::to_string(d + 1);
    for (auto v : eurocode::design_checks(basis, env, in)) {
      if (v.id.rfind("dynamic_factor_eq_6_15", 0) != 0) continue;  // the rest: the bridge's and the campaign's
      v.id = g.name + "/" + deck + "/" + v.id;
      if (v.governing && v.governing->x_m) *v.governing->x_m += e.x_begin_m;
      v.note +=
          (v.note.empty() ? "" : "; ") + std::string("deck ") + std::to_string(d + 1) +
          " alone (the modal solver runs each deck alone, the usual design practice), L_Phi = " + label(in.determinant_length_m) +
          " m (its longest span), n0 = " + label(basis.n0_hz) + " Hz";
      verdicts.push_back(std::move(v));
    }
    json part = dynamic_factors_json(g.name, env);
    for (json& t : part["trains"]) {
      for (std::size_t k = 0; k < t["sections"].size(); ++k) {
        t["sections"][k]["x_m"] = line[k];
        t["sections"][k]["deck"] = d + 1;
      }
      // Issue 39: the deck's supports along the line, by the chain's index (design_load_effects matches by x).
      for (std::size_t k = 0; k < t.value("supports", json::array()).size(); ++k) {
        json& sup = t["supports"][k];
        sup["x_m"] = sup["x_m"].get<double>() + e.x_begin_m;
        sup["support"] = stored_supports[k];
        sup["deck"] = d + 1;
      }
    }
    if (entry.is_null()) {
      entry = std::move(part);
      continue;
    }
    for (std::size_t t = 0; t < part["trains"].size(); ++t) {
      for (const json& s : part["trains"][t]["sections"]) entry["trains"][t]["sections"].push_back(s);
      if (part["trains"][t].contains("supports"))
        for (const json& s : part["trains"][t]["supports"]) entry["trains"][t]["supports"].push_back(s);
    }
  }
  if (entry.is_null()) entry = {{"group", g.name}, {"speeds_kmh", json::array()}, {"trains", json::array()}};
  entry["deck_n0_hz"] = deck_n0;
  return entry;
}

// A viaduct's static LM71 checks (EN 1990 A2.4.4.2.3) per deck and per joint (issue 39), on the bare
// structure (the decks then carry LM71 alone, the track's coupling left out as in the single-deck checks):
// each deck alone for its L/600 under its own Φ and, at the viaduct's two abutments, its end rotation;
// each joint's θ1 + θ2 and step from lm71_deck_end_effects × the larger Φ of its two decks (the shorter
// deck's: Φ falls with L_Φ). Every bridge variant (the bounds: "bridge@<variant>/…"), as lm71_bridge_checks.
void lm71_viaduct_variant_checks(const Prepared& p, int v, std::vector<eurocode::Verdict>& verdicts);

void lm71_viaduct_checks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v) {
    // An uncertain run's variant is one sample, not a bridge to verify (as lm71_bridge_checks).
    if (c.variants[static_cast<std::size_t>(v)].run >= 0) continue;
    lm71_viaduct_variant_checks(p, v, verdicts);
  }
}

void lm71_viaduct_variant_checks(const Prepared& p, int v, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  const std::string bridge = v == 0 ? "bridge/" : "bridge@" + c.variants[static_cast<std::size_t>(v)].name + "/";
  auto variant_named = [&](eurocode::Verdict& vd) {
    if (has_bounds(c) && vd.governing) vd.governing->variant = c.variants[static_cast<std::size_t>(v)].name;
  };
  const std::vector<DeckExtent> decks = deck_extents(c.bridge);
  const int n = static_cast<int>(decks.size());
  eurocode::ModalBasisOptions bo;
  bo.damping_ratio = 0.0;
  std::vector<double> Phi(decks.size());
  for (int d = 0; d < n; ++d) {
    const DeckExtent& e = decks[static_cast<std::size_t>(d)];
    const eurocode::DesignCheckInput in = deck_check_input(c, d);
    Phi[static_cast<std::size_t>(d)] = in.maintenance == eurocode::TrackMaintenance::careful
                                           ? eurocode::phi_2(in.determinant_length_m)   // EN 1991-2 Eq. (6.4)
                                           : eurocode::phi_3(in.determinant_length_m);  // EN 1991-2 Eq. (6.5)
    std::vector<double> local;
    for (double x : c.outputs.sections_m)
      if (x >= e.x_begin_m - 1e-9 && x <= e.x_end_m + 1e-9) local.push_back(x - e.x_begin_m);
    const std::string prefix = bridge + "deck" + std::to_string(d + 1) + "/";
    if (local.empty()) {
      eurocode::Verdict v;
      v.id = prefix + "vertical_deflection";
      v.quantity = "max vertical deck deflection under LM71 x Phi (x alpha)";
      v.clause = "EN 1990 A2.4.4.2.3(1)";
      v.status = eurocode::CheckStatus::not_checked;
      v.has_value = false;
      v.note = "no section on deck " + std::to_string(d + 1) + " (outputs.sections_m): its deflection was not checked";
      verdicts.push_back(std::move(v));
      continue;
    }
    const BridgeInput one = deck_alone(modal_bridge(variant_bridge(c, v), variant_track(c, v)), d);
    const StructureModel model = StructureModel::build(one, std::nullopt);  // the basis points at it
    const eurocode::ModalBasis basis = eurocode::build_modal_basis(model, bo);
    for (auto vd : eurocode::lm71_checks(basis, local, in)) {
      if (vd.governing && vd.governing->x_m) *vd.governing->x_m += e.x_begin_m;
      if (vd.id == "end_rotation_abutment") {
        // Only the viaduct's two ends meet an embankment; a deck end at a joint is checked as θ1 + θ2 below.
        const double x = vd.governing && vd.governing->x_m ? *vd.governing->x_m : 0.0;
        const bool first = d == 0 && std::abs(x - e.x_begin_m) < 1e-6, last = d == n - 1 && std::abs(x - e.x_end_m) < 1e-6;
        if (!first && !last) continue;
      }
      vd.id = prefix + vd.id;
      vd.note +=
          "; deck " + std::to_string(d + 1) + " alone, L_Phi = " + label(in.determinant_length_m) + " m (its longest span)";
      variant_named(vd);
      verdicts.push_back(std::move(vd));
    }
  }
  const std::vector<eurocode::DeckEndEffects> ends =
      eurocode::lm71_deck_end_effects(p.bare_of(v), c.checks.lm71_alpha, design_check_input(c).static_step_m);
  for (const eurocode::DeckEndEffects& de : ends) {
    if (de.abutment) {
      // The abutments' rotation is above, per deck; their end displacement relative to the embankment
      // (EN 1991-2 6.5.4.5.2 applies at an abutment as at a joint), the deck's own Φ: as the joints'.
      const int d = de.left_deck < 0 ? 0 : de.left_deck;
      const double phi = Phi[static_cast<std::size_t>(d)];
      eurocode::Verdict va = eurocode::check_deck_end_displacement(phi * de.displacement_m, eurocode::DeckEnd::abutment,
                                                                   eurocode::GoverningCase{"LM71", 0.0, de.x_m}, c.checks.limits);
      va.id = bridge + "deck" + std::to_string(d + 1) + "/" + va.id;
      va.note += "; LM71 x alpha x Phi, static, bare deck; Phi = " + label(phi) + " (EN 1991-2 6.4.5.2, deck " +
                 std::to_string(d + 1) + "'s, L_Phi its longest span); the deck end's own w, the embankment taken as fixed";
      variant_named(va);
      verdicts.push_back(std::move(va));
      continue;
    }
    const std::size_t l = static_cast<std::size_t>(de.left_deck);
    const double phi = std::max(Phi[l], Phi[l + 1]);
    const std::string joint = "joint" + std::to_string(de.left_deck + 1) + "-" + std::to_string(de.left_deck + 2);
    const std::string how = "LM71 x alpha x Phi, static, bare decks; Phi = " + label(phi) +
                            " (EN 1991-2 6.4.5.2, the larger of the two decks' Phi" +
                            (c.checks.maintenance == eurocode::TrackMaintenance::careful ? "2" : "3") +
                            ", each with L_Phi its longest span) between decks " + std::to_string(de.left_deck + 1) + " and " +
                            std::to_string(de.left_deck + 2);
    eurocode::Verdict vr = eurocode::check_end_rotation(phi * de.rotation_rad, eurocode::DeckEnd::between_decks,
                                                        eurocode::GoverningCase{"LM71", 0.0, de.x_m}, c.checks.limits);
    vr.id = bridge + joint + "/" + vr.id;
    vr.note += "; " + how;
    eurocode::end_rotation_for_track(vr, c.checks.deck, eurocode::DeckEnd::between_decks, c.checks.limits);
    variant_named(vr);
    verdicts.push_back(std::move(vr));
    eurocode::Verdict vs = eurocode::check_deck_end_displacement(phi * de.displacement_m, eurocode::DeckEnd::between_decks,
                                                                 eurocode::GoverningCase{"LM71", 0.0, de.x_m}, c.checks.limits);
    vs.id = bridge + joint + "/" + vs.id;
    vs.note += "; " + how;
    variant_named(vs);
    verdicts.push_back(std::move(vs));
  }
}

// The static LM71 checks (L/600, end rotations: EN 1990 A2.4.4.2.3) of every bridge variant that no
// nominal modal group checks: they belong to the bridge, not to a solver (a campaign of FE groups alone had
// none and passed a deck at L/565). Ids "bridge/…", "bridge@<variant>/…" on a bound; a static reference
// computed here, as the modal groups' (docs/campaign.md).
void lm71_bridge_checks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v) {
    const bool checked = std::any_of(c.groups.begin(), c.groups.end(), [&](const TrainGroup& g) {
      return g.solver == GroupSolver::modal && g.run < 0 && g.variant == v && !g.speeds_m_per_s.empty();
    });
    // An uncertain run's variant is one sample, not a bridge to verify: the verdicts stay the nominal
    // campaign's (docs/uncertainty.md).
    const bool sample =
        std::any_of(c.groups.begin(), c.groups.end(), [&](const TrainGroup& g) { return g.variant == v && g.run >= 0; });
    if (checked || sample) continue;
    eurocode::ModalBasisOptions bo;
    bo.damping_ratio = 0.0;
    const eurocode::ModalBasis basis = eurocode::build_modal_basis(p.bare_of(v), bo);
    const std::string prefix = v == 0 ? "bridge/" : "bridge@" + c.variants[static_cast<std::size_t>(v)].name + "/";
    for (auto vd : eurocode::lm71_checks(basis, c.outputs.sections_m, design_check_input(c))) {
      vd.id = prefix + vd.id;
      if (has_bounds(c) && vd.governing) vd.governing->variant = c.variants[static_cast<std::size_t>(v)].name;
      verdicts.push_back(std::move(vd));
    }
  }
}

// A single deck's end displacement at its abutments (EN 1991-2 6.5.4.5.2, issue 39): the deck end's own w
// under LM71 x alpha x Phi, static on the bare deck, the embankment taken as fixed — checked where the
// campaign gives limits.deck_end_displacement_m with its source. Without it no verdict: the clause's values
// are unconfirmed (eurocode/limits.hpp), and a not_checked one would make every single deck's run
// incomplete (a viaduct's joints are not_checked without it already, and its abutments with them). Ids
// "bridge/deck_end_displacement_abutment@x=…" (make_ids_unique), per bridge variant as lm71_bridge_checks.
void single_deck_end_displacement_checks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  const eurocode::DesignCheckInput in = design_check_input(c);
  const double phi = in.maintenance == eurocode::TrackMaintenance::careful
                         ? eurocode::phi_2(in.determinant_length_m)   // Eq. (6.4)
                         : eurocode::phi_3(in.determinant_length_m);  // Eq. (6.5)
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v) {
    const bool sample =  // an uncertain run's variant is one sample, not a bridge to verify (lm71_bridge_checks)
        std::any_of(c.groups.begin(), c.groups.end(), [&](const TrainGroup& g) { return g.variant == v && g.run >= 0; });
    if (sample) continue;
    const std::string prefix = v == 0 ? "bridge/" : "bridge@" + c.variants[static_cast<std::size_t>(v)].name + "/";
    const std::vector<eurocode::DeckEndEffects> ends =
        eurocode::lm71_deck_end_effects(p.bare_of(v), c.checks.lm71_alpha, in.static_step_m);
    // Deck ends on rigid bearings do not move: nothing to check. On elastic bearings (or past a bearing)
    // they do, and without the limit the check is not_checked, naming its key: the run is incomplete.
    if (!c.checks.limits.deck_end_displacement_m &&
        std::all_of(ends.begin(), ends.end(), [](const eurocode::DeckEndEffects& de) { return de.displacement_m == 0.0; }))
      continue;
    for (const eurocode::DeckEndEffects& de : ends) {
      eurocode::Verdict va = eurocode::check_deck_end_displacement(phi * de.displacement_m, eurocode::DeckEnd::abutment,
                                                                   eurocode::GoverningCase{"LM71", 0.0, de.x_m}, c.checks.limits);
      va.id = prefix + va.id;
      if (has_bounds(c) && va.governing) va.governing->variant = c.variants[static_cast<std::size_t>(v)].name;
      va.note += "; LM71 x alpha x Phi, static, bare deck; Phi = " + label(phi) +
                 " (EN 1991-2 6.4.5.2); the deck end's own w, the embankment taken as fixed";
      verdicts.push_back(std::move(va));
    }
  }
}

// A viaduct's deck acceleration per deck (issue 39): "bridge/deck<d>/deck_acceleration", the largest over
// the deck's own sections of every group's nominal cells (r.gov_deck), against the campaign's limit; the
// campaign's "deck_acceleration" (the largest over every deck) stays the contract. A deck without a section
// has no value: incomplete. Statuses follow reconcile_deck_accelerations.
std::vector<eurocode::Verdict> per_deck_acceleration_verdicts(const Prepared& p, const CellReduction& r) {
  const Campaign& c = *p.campaign;
  std::vector<eurocode::Verdict> out;
  for (std::size_t d = 0; d < r.gov_deck.size(); ++d) {
    const Governing& gv = r.gov_deck[d];
    eurocode::Verdict v = gv.found()
                              ? eurocode::check_deck_acceleration(gv.value, c.checks.deck, governing_case(p, gv), c.checks.limits)
                              : eurocode::check_deck_acceleration(0.0, c.checks.deck, std::nullopt, c.checks.limits);
    v.id = "bridge/deck" + std::to_string(d + 1) + "/deck_acceleration";
    if (!gv.found()) {
      v.status = eurocode::CheckStatus::incomplete;
      v.has_value = false;
      v.utilisation = 0.0;
    }
    flag_contact_loss(v);
    out.push_back(std::move(v));
  }
  return out;
}

// Verdict ids are keys (JUnit test names): design_checks names both end rotations alike, so a repeated
// id gets the section it was checked at.
void make_ids_unique(std::vector<eurocode::Verdict>& verdicts) {
  std::map<std::string, int> seen;
  for (const auto& v : verdicts) ++seen[v.id];
  for (auto& v : verdicts)
    if (seen[v.id] > 1 && v.governing && v.governing->x_m) v.id += "@x=" + label(*v.governing->x_m);
}

}  // namespace

std::vector<eurocode::Verdict> campaign_verdicts(const Prepared& p, const std::vector<Case>& cases,
                                                 const std::vector<const CaseResult*>& by_index, const CellReduction& r,
                                                 json& j) {
  std::vector<eurocode::Verdict> verdicts{deck_acceleration_verdict(p, r)};
  for (auto& v : per_deck_acceleration_verdicts(p, r)) verdicts.push_back(std::move(v));  // a viaduct's (issue 39)
  if (auto v = comfort_verdict(p, r, j)) verdicts.push_back(*v);
  if (auto v = speed_range_verdict(*p.campaign, j)) verdicts.push_back(*v);
  group_checks(p, cases, by_index, j, verdicts);
  deflection_under_tracks(p, verdicts);  // issue 40: L/600 under the loaded track, w + e·φ
  // A deck with torsion (issue 40): its twist and torsional frequency, no longer beyond the model.
  const std::vector<eurocode::Verdict> torsion = torsion_verdicts(p);
  verdicts.insert(verdicts.end(), torsion.begin(), torsion.end());
  if (!torsion.empty()) {  // no FE or interaction case recorded it: not checked (EN 1990 A2.4.4.2.2(1) names HSLM too)
    eurocode::Verdict twist =
        r.twist.found() ? dynamic_twist_verdict(p, r.twist.value, governing_case(p, r.twist)) : dynamic_twist_not_checked(p);
    require_hslm_twist(*p.campaign, twist, j);  // HSLM on the modal solver only: a pass resting on the other trains
    verdicts.push_back(std::move(twist));
  }
  for (const auto& v : eurocode::not_checkable_in_planar_model())
    if (torsion.empty() || v.id != "deck_twist") verdicts.push_back(v);
  lateral_verdicts(*p.campaign, verdicts, j);  // issue 40: the lateral ones, where bridge.EI_lateral_Nm2 is given
  make_ids_unique(verdicts);
  reconcile_deck_accelerations(*p.campaign, verdicts);
  return verdicts;
}

// The per-deck deck accelerations against the campaign's (issue 39). The campaign's verdict is the one its
// post-run checks (speed refinement, the sections' coverage, the damping bracket, the HSLM set, the damping
// source) examine and may raise or downgrade; a deck's own stored maximum can show a fail by itself, but a
// pass only as far as those checks went:
//   the deck the campaign's verdict governs on takes its value, governing case and status;
//   another deck above the limit fails; at or below it, it passes where the campaign's verdict passes,
//   takes the campaign's status where that is incomplete or unresolved (the reason holds for every deck), and
//   is unresolved where the campaign's fails on another deck (the post-run checks run on a passing verdict
//   only: this deck's peaks between the speeds analysed were not searched).
// Idempotent: called when the verdicts are formed and after the post-run checks.
void reconcile_deck_accelerations(const Campaign& c, std::vector<eurocode::Verdict>& verdicts) {
  if (c.bridge.n_decks() < 2) return;
  const auto all =
      std::find_if(verdicts.begin(), verdicts.end(), [](const eurocode::Verdict& v) { return v.id == "deck_acceleration"; });
  if (all == verdicts.end()) return;
  const std::vector<DeckExtent> decks = deck_extents(c.bridge);
  const int governs_on = all->has_value && all->governing && all->governing->x_m ? deck_of(c.bridge, *all->governing->x_m) : -1;
  for (std::size_t d = 0; d < decks.size(); ++d) {
    const std::string id = "bridge/deck" + std::to_string(d + 1) + "/deck_acceleration";
    const auto v = std::find_if(verdicts.begin(), verdicts.end(), [&](const eurocode::Verdict& x) { return x.id == id; });
    if (v == verdicts.end()) continue;
    const std::string where = "deck " + std::to_string(d + 1) + " (x " + label(decks[d].x_begin_m) + " to " +
                              label(decks[d].x_end_m) + " m): the largest over its sections of every group";
    if (!v->has_value) {
      v->status = eurocode::CheckStatus::incomplete;
      v->note = where + ": no finite deck acceleration on this deck (no section on it, outputs.sections_m): not checked";
      continue;
    }
    const std::string was = to_string(all->status);
    if (static_cast<int>(d) == governs_on) {
      v->value = all->value;
      v->utilisation = all->utilisation;
      v->governing = all->governing;
      v->status = all->status;
      v->note = where + "; the campaign's deck_acceleration governs on this deck: its value and status (" + was +
                "), post-run checks included";
      continue;
    }
    v->utilisation = v->value / v->limit;
    v->note = where;
    if (v->value > v->limit) {
      v->status = eurocode::CheckStatus::fail;
    } else if (all->status == eurocode::CheckStatus::pass) {
      v->status = eurocode::CheckStatus::pass;
      v->note += "; the campaign's deck_acceleration passes, post-run checks included";
    } else if (all->status == eurocode::CheckStatus::fail) {
      v->status = eurocode::CheckStatus::unresolved;
      v->note += "; below the limit at the speeds analysed, but the campaign's deck_acceleration fails on deck " +
                 std::to_string(governs_on + 1) +
                 ": the post-run checks a pass needs (speed refinement, sections, damping bracket) were not made";
    } else {
      v->status = all->status;
      v->note += "; as the campaign's deck_acceleration (" + was + "), whose reason holds for every deck";
    }
  }
}

}  // namespace viaduct::campaigns
