#include "campaigns/cases/cases.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <deque>
#include <map>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/file/parallel.hpp"
#include "engine/coupled_passage.hpp"
#include "engine/divergence.hpp"
#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "eurocode/filter.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/irregularity_input.hpp"

namespace viaduct::campaigns {
namespace {

// A case's metrics record with the group's and train's shape, values zero: the columns every case of
// that (group, train) stores, whatever its outcome.
CaseMetrics metrics_layout(const Campaign& c, const TrainGroup& g, const TrainModel* mb) {
  CaseMetrics m;
  for (double x : c.outputs.sections_m) {
    SectionMetrics s;
    s.x_m = x;
    if (g.solver != GroupSolver::modal) s.raw_acceleration_ms2 = 0.0;
    if (c.bridge.has_torsion()) {  // issue 40: the other tracks and the edges (a modal group's too)
      for (int k = 0; k < n_tracks(c); ++k)
        if (k != g.loaded_track) s.other_track_acceleration_ms2.emplace_back(k, 0.0);
      s.edge_acceleration_ms2 = {{-c.deck_width_m / 2, 0.0}, {c.deck_width_m / 2, 0.0}};
    }
    s.shear_N = 0.0;  // issue 39 item 3: every group records V and R
    m.sections.push_back(s);
  }
  const int n_supports = static_cast<int>(supports_of(variant_bridge(c, g.variant)).size());
  for (int k = 0; k < n_supports; ++k) m.supports.push_back(SupportMetrics{k, 0.0, 0.0});
  if (g.solver != GroupSolver::modal && c.bridge.has_torsion()) m.deck_twist_m = 0.0;  // issue 40
  if (g.solver == GroupSolver::interaction && mb) {
    std::vector<int> vehicles;
    if (c.outputs.vehicles) vehicles = *c.outputs.vehicles;
    else
      for (int k = 0; k < static_cast<int>(mb->vehicles().size()); ++k) vehicles.push_back(k);
    for (int v : vehicles) {
      VehicleMetrics vm;
      vm.vehicle = v;
      if (!mb->vehicles()[v].bogie_z.empty()) vm.bogie_acceleration_ms2 = 0.0;
      m.vehicles.push_back(vm);
    }
    for (int w : c.outputs.wheels) m.wheels.push_back(WheelMetrics{w, 0.0, 0.0});
    m.contact_loss = false;
  }
  return m;
}

std::string history_csv(const History& h) {
  std::ostringstream s;
  for (std::size_t k = 0; k < h.columns.size(); ++k) s << (k ? "," : "") << h.columns[k];
  s << "\n";
  char buf[40];
  const std::size_t nc = h.columns.size();
  for (std::size_t r = 0; r < h.n_rows(); ++r) {
    for (std::size_t k = 0; k < nc; ++k) {
      std::snprintf(buf, sizeof buf, "%.17g", h.values[r * nc + k]);
      s << (k ? "," : "") << buf;
    }
    s << "\n";
  }
  return s.str();
}

// A modal passage's histories in the FE history's column names, so that the report reads both alike.
std::string modal_history_csv(const eurocode::ModalPassageResult& res, const std::vector<double>& sections_m) {
  std::ostringstream s;
  s << "t_s";
  for (const auto q : {metric_name::displacement, metric_name::raw_acceleration, metric_name::bending_moment})
    for (double x : sections_m) s << "," << metric_name::at_section(q, x);
  s << "\n";
  char buf[40];
  const auto& h = res.history;
  for (std::size_t r = 0; r < h.t_s.size(); ++r) {
    std::snprintf(buf, sizeof buf, "%.17g", h.t_s[r]);
    s << buf;
    for (const auto* q : {&h.displacement_m, &h.acceleration_ms2, &h.moment_Nm})
      for (std::size_t k = 0; k < sections_m.size(); ++k) {
        std::snprintf(buf, sizeof buf, ",%.17g", (*q)[k][r]);
        s << buf;
      }
    s << "\n";
  }
  return s.str();
}

}  // namespace

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

double common_period_m(const Campaign& campaign, double profile_length_m) {
  double longest = psd::band_D1().lambda_max_m;  // the scaling band
  for (const auto& s : campaign.irregularities.band_sets)
    if (!s.smooth) longest = std::max(longest, psd::longest_wavelength_m(s.bands));
  return std::max(profile_length_m + campaign.irregularities.dx_m, 2.0 * longest);
}

namespace {

// The FE model of the bridge and track, the modal groups' bridge, and each bound's, with their cut-offs.
void prepare_models(const Campaign& c, Prepared& p) {
  try {
    p.fe = std::make_unique<StructureModel>(StructureModel::build(c.bridge, c.track));
    // The modal groups' bridge: the deck plus the track's mass (modal_bridge), the mass the FE groups carry.
    p.bare = std::make_unique<StructureModel>(StructureModel::build(modal_bridge(c.bridge, c.track), std::nullopt));
  } catch (const FieldError& e) {
    throw e.input_error("");  // the campaign's bridge and track sit at the root, as in MODEL.json
  } catch (const std::invalid_argument& e) {
    throw InputError(c.track ? "/track" : "/bridge", std::string("found a model the FE engine rejects: ") + e.what());
  }
  p.acceleration_cutoff_hz =
      c.outputs.acceleration_cutoff_hz > 0 ? c.outputs.acceleration_cutoff_hz : en_acceleration_cutoff_hz(c, 0);
  // Bounds: each variant's FE model, modal bridge and cut-off (its own n0 and n3).
  const int nv = static_cast<int>(c.variants.size());
  p.variant_fe.resize(static_cast<std::size_t>(nv));
  p.variant_bare.resize(static_cast<std::size_t>(nv));
  p.variant_cutoff_hz.assign(static_cast<std::size_t>(nv), p.acceleration_cutoff_hz);
  each_in_parallel(nv - 1, [&](int i) {  // a study's runs: hundreds of variants, each its own models
    const int v = i + 1;
    try {
      p.variant_fe[v] = std::make_unique<StructureModel>(StructureModel::build(variant_bridge(c, v), variant_track(c, v)));
      p.variant_bare[v] = std::make_unique<StructureModel>(
          StructureModel::build(modal_bridge(variant_bridge(c, v), variant_track(c, v)), std::nullopt));
    } catch (const std::invalid_argument& e) {
      throw InputError("/bounds", std::string("found a bridge variant the FE engine rejects: ") + e.what());
    }
    if (!(c.outputs.acceleration_cutoff_hz > 0)) p.variant_cutoff_hz[v] = en_acceleration_cutoff_hz(c, v);
  });
  // A deck of several tracks (issue 40): each variant's model with each further track loaded.
  if (n_tracks(c) > 1) {
    p.track_fe.resize(static_cast<std::size_t>(nv));
    for (int v = 0; v < nv; ++v) {
      p.track_fe[v].resize(static_cast<std::size_t>(n_tracks(c)));
      for (int k = 1; k < n_tracks(c); ++k) try {
          p.track_fe[v][k] = std::make_unique<StructureModel>(StructureModel::build(track_bridge(c, v, k), variant_track(c, v)));
        } catch (const std::invalid_argument& e) {
          throw InputError("/bridge/tracks/" + std::to_string(k),
                           std::string("found a model with this track loaded that the FE engine rejects: ") + e.what());
        }
    }
  }
  // A deck with torsion (issue 40): the modal groups' decks, each variant with each track loaded.
  const bool any_modal =
      std::any_of(c.groups.begin(), c.groups.end(), [](const TrainGroup& g) { return g.solver == GroupSolver::modal; });
  if (c.bridge.has_torsion() && any_modal) {
    p.modal_track.resize(static_cast<std::size_t>(nv));
    for (int v = 0; v < nv; ++v)
      for (int k = 0; k < n_tracks(c); ++k) try {
          p.modal_track[v].push_back(
              std::make_unique<StructureModel>(StructureModel::build(modal_track_bridge(c, v, k), std::nullopt)));
        } catch (const std::invalid_argument& e) {
          throw InputError(n_tracks(c) > 1 ? "/bridge/tracks/" + std::to_string(k) : std::string("/bridge"),
                           std::string("found a modal deck with this track loaded that the FE engine rejects: ") + e.what());
        }
  }
  p.profile_x0_m = p.fe->running_beam().x_begin();
}

// An interaction train's multibody model, with the vehicles and wheels the outputs ask for checked
// against it.
std::unique_ptr<TrainModel> prepare_train(const Campaign& c, const TrainGroup& g, std::size_t ti, const std::string& gp) {
  std::unique_ptr<TrainModel> mb;
  try {
    mb = std::make_unique<TrainModel>(TrainModel::build(*g.trains[ti].multibody));
  } catch (const std::invalid_argument& e) {
    throw InputError(gp + "/trains", std::string("found a train the vehicle model rejects: ") + e.what());
  }
  const int nv = static_cast<int>(mb->vehicles().size()), nw = static_cast<int>(mb->wheels().size());
  if (c.outputs.vehicles)
    for (std::size_t k = 0; k < c.outputs.vehicles->size(); ++k)
      if ((*c.outputs.vehicles)[k] >= nv)
        throw InputError("/outputs/vehicles/" + std::to_string(k), "found " + std::to_string((*c.outputs.vehicles)[k]) +
                                                                       ", expected a vehicle index < " + std::to_string(nv) +
                                                                       " (train " + g.trains[ti].name + ")");
  for (std::size_t k = 0; k < c.outputs.wheels.size(); ++k)
    if (c.outputs.wheels[k] >= nw)
      throw InputError("/outputs/wheels/" + std::to_string(k), "found " + std::to_string(c.outputs.wheels[k]) +
                                                                   ", expected a wheel index < " + std::to_string(nw) +
                                                                   " (train " + g.trains[ti].name + ")");
  return mb;
}

// Group gi's modal basis and passage plan (none unless modal).
void prepare_modal_group(const Campaign& c, std::size_t gi, Prepared& p) {
  const TrainGroup& g = c.groups[gi];
  const std::string gp = "/trains/" + std::to_string(g.source_index);
  if (g.solver == GroupSolver::modal) {
    eurocode::ModalBasisOptions bo;
    bo.cutoff_hz = g.modal.cutoff_hz;
    bo.n_modes = g.modal.n_modes;
    bo.damping = eurocode::ModalDamping::uniform;
    bo.damping_ratio = g.modal.damping_ratio;
    bo.deck_damping_ratios = g.modal.deck_damping_ratios;
    try {
      // A viaduct's: each deck alone (issue 39), the decks' modes on the chain's DOFs.
      p.modal[gi] = std::make_unique<eurocode::ModalBasis>(eurocode::build_deck_modal_basis(p.modal_of(g), bo));
    } catch (const std::invalid_argument& e) {
      throw InputError(gp + "/modal", std::string("found options the modal solver rejects: ") + e.what());
    }
    try {
      p.modal_plan[gi] = std::make_unique<eurocode::ModalPassagePlan>(*p.modal[gi], modal_run_options(c, g));
    } catch (const std::exception&) {
      // Left null: each case runs run_modal_passage and stores the refusal as its status, as before.
    }
  }
}

// Group gi: its trains' multibody models and the metric columns of its cases.
void prepare_group(const Campaign& c, std::size_t gi, Prepared& p) {
  const TrainGroup& g = c.groups[gi];
  const std::string gp = "/trains/" + std::to_string(g.source_index);
  p.multibody[gi].resize(g.trains.size());
  for (std::size_t ti = 0; ti < g.trains.size(); ++ti) {
    if (g.solver == GroupSolver::interaction) p.multibody[gi][ti] = prepare_train(c, g, ti, gp);
    p.case_columns[gi].push_back(metric_column_names(metrics_layout(c, g, p.multibody[gi][ti].get())));
    for (const auto& col : p.case_columns[gi].back())
      if (std::find(p.columns.begin(), p.columns.end(), col) == p.columns.end()) p.columns.push_back(col);
  }
}

// One synthesis plan per random band set over the running beam; the defects checked against its window
// now, not in the middle of the run.
void prepare_plans(const Campaign& c, Prepared& p) {
  const IrregularitySpec& irr = c.irregularities;
  const BeamMesh& run = p.fe->running_beam();
  const double profile_length = run.x_end() - run.x_begin();
  p.plans.resize(irr.band_sets.size());
  const double period = common_period_m(c, profile_length);
  for (std::size_t b = 0; b < irr.band_sets.size(); ++b) {
    if (irr.band_sets[b].smooth) continue;
    psd::ProfileOptions po;
    po.spectrum = irr.spectrum;
    po.bands = irr.band_sets[b].bands;
    po.length_m = profile_length;
    po.dx_m = irr.dx_m;
    po.period_m = period;
    po.scaling = irr.scaling;
    po.target_sigma_m = irr.sigma_m;
    try {
      p.plans[b] = std::make_unique<psd::SynthesisPlan>(psd::make_plan(po));
      psd::Profile probe;
      probe.dx_m = irr.dx_m;
      probe.z_m.assign(p.plans[b]->n_out, 0.0);
      std::vector<psd::Defect> shifted = irr.defects;
      for (auto& d : shifted) d.centre_m -= p.profile_x0_m;
      psd::add_defects(shifted, probe);
    } catch (const psd::InvalidInput& e) {
      std::string field = e.field;
      if (field == "length_m" || field == "period_m") field = "dx_m";
      if (field == "wavelength_m") field = "bands";
      psd::rethrow_at(e, "/irregularities/" + field);
    }
  }
}

}  // namespace

std::unique_ptr<Prepared> prepare(const Campaign& c) {
  auto p = std::make_unique<Prepared>();
  p->campaign = &c;
  prepare_models(c, *p);
  p->modal.resize(c.groups.size());
  p->modal_plan.resize(c.groups.size());
  p->multibody.resize(c.groups.size());
  p->case_columns.resize(c.groups.size());
  // The modal bases side by side (a study's hundreds of groups), then each group's trains in order; a
  // group's refusal is named where the serial build would have met it (its basis before its trains).
  std::vector<std::exception_ptr> modal_refused(c.groups.size());
  each_in_parallel(static_cast<int>(c.groups.size()), [&](int gi) {
    try {
      prepare_modal_group(c, static_cast<std::size_t>(gi), *p);
    } catch (...) {
      modal_refused[static_cast<std::size_t>(gi)] = std::current_exception();
    }
  });
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi) {
    if (modal_refused[gi]) std::rethrow_exception(modal_refused[gi]);
    prepare_group(c, gi, *p);
  }
  prepare_plans(c, *p);
  return p;
}

IrregularityProfile case_profile(const Prepared& p, const Case& c, psd::Profile* scratch) {
  if (c.band < 0 || p.campaign->irregularities.band_sets[c.band].smooth) return {};
  psd::Profile local;
  psd::Profile& prof = scratch ? *scratch : local;
  // Realisation k of the campaign seed: the same phases at every speed and in every nested set.
  psd::realise(*p.plans[c.band], c.seed, static_cast<std::uint64_t>(c.realisation), prof);
  std::vector<psd::Defect> shifted = p.campaign->irregularities.defects;
  for (auto& d : shifted) d.centre_m -= p.profile_x0_m;  // psd's window starts at 0, the rail at x0
  psd::add_defects(shifted, prof);
  return IrregularityProfile(p.profile_x0_m, prof.dx_m, prof.z_m);
}

namespace {

// The free vibration after the last axle: at least a period of the lowest mode (free_vibration_floor_s),
// and at least the band limit's half-length, which reaches that far past the last sample, so that the
// passage's end is filtered like its middle (eurocode/filter.hpp).
SolverSettings with_free_vibration_tail(const Prepared& p, const TrainGroup& g, SolverSettings s) {
  eurocode::BandLimit bl;
  bl.cutoff_hz = p.cutoff_of(g.variant);
  bl.sample_rate_hz = 1.0 / s.dt_s;
  s.free_vibration_s =
      std::max({s.free_vibration_s, eurocode::band_limit_half_length_s(bl), free_vibration_floor_s(*p.campaign, g.variant)});
  return s;
}

OutputRequest fe_outputs(const Campaign& c) {
  OutputRequest out;
  out.sections_m = c.outputs.sections_m;
  out.history_every = 1;             // the band limit needs every step
  out.shear = out.reactions = true;  // issue 39 item 3: the design shear and reactions
  return out;
}

PassageInput moving_force_input(const Prepared& p, const Case& cs) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[cs.group];
  PassageInput in;
  in.bridge = track_bridge(c, g.variant, g.loaded_track);
  in.track = variant_track(c, g.variant);
  in.axles = g.trains[cs.train].axles;
  in.speed_m_per_s = cs.speed_m_per_s;
  in.solver = with_free_vibration_tail(p, g, c.solver);
  in.outputs = fe_outputs(c);
  return in;
}

InteractionInput interaction_input(const Prepared& p, const Case& cs) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[cs.group];
  InteractionInput in;
  in.speed_m_per_s = cs.speed_m_per_s;
  in.solver = with_free_vibration_tail(p, g, case_solver(c, g, cs.speed_m_per_s));
  in.outputs = fe_outputs(c);
  in.outputs.wheel_histories = c.outputs.wheels;
  in.irregularity = case_profile(p, cs);
  if (c.start_on_track) in.start_x_m = on_track_start_x_m(p.fe_of(g), *p.multibody[cs.group][cs.train]);
  return in;
}

// A deck with torsion (issue 40): the band-limited |a| on the deck's other lines y, w + y·φ = (w + e·φ) +
// (y − e)·φ, from the loaded track's acceleration column and φ̈ (both band-limited: the filter is linear).
void other_lines(const History& h, const std::string& x_label, double cutoff_hz, double e_loaded, const Campaign& c,
                 SectionMetrics& sm) {
  std::size_t it = 0, ia = 0, ip = 0;
  for (std::size_t k = 0; k < h.columns.size(); ++k) {
    if (h.columns[k] == "t_s") it = k;
    if (h.columns[k] == std::string(metric_name::raw_acceleration) + "@x=" + x_label) ia = k;
    if (h.columns[k] == "twist_a_rad_s2@x=" + x_label) ip = k;
  }
  const std::size_t nc = h.columns.size(), nr = h.n_rows();
  if (ip == 0 || nr < 2) throw std::logic_error("a deck with torsion without its twist history at x = " + x_label);
  std::vector<double> a(nr), phi(nr);
  for (std::size_t r = 0; r < nr; ++r) a[r] = h.values[r * nc + ia], phi[r] = h.values[r * nc + ip];
  eurocode::BandLimit bl;
  bl.cutoff_hz = cutoff_hz;
  bl.sample_rate_hz = 1.0 / (h.values[nc + it] - h.values[it]);
  bl.at_rest_before = true;
  a = eurocode::band_limited(a, bl);
  phi = eurocode::band_limited(phi, bl);
  auto peak = [&](double y) {
    double p = 0.0;
    for (std::size_t r = 0; r < nr; ++r) p = std::max(p, std::abs(a[r] + (y - e_loaded) * phi[r]));
    return p;
  };
  const std::vector<double> e = track_eccentricities_m(c);
  for (auto& [k, v] : sm.other_track_acceleration_ms2) v = peak(e[static_cast<std::size_t>(k)]);
  for (auto& [y, v] : sm.edge_acceleration_ms2) v = peak(y);
}

// A finite-element or interaction passage's metrics record.
CaseMetrics passage_metrics(const Prepared& p, const Case& cs, const PassageResult& res) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[cs.group];
  const TrainModel* mb = g.solver == GroupSolver::interaction ? p.multibody[cs.group][cs.train].get() : nullptr;
  CaseMetrics m = metrics_layout(c, g, mb);
  // Deck acceleration: raw, and band-limited at the EN 1990 A2.4.4.2.1(4)P cut-off
  // (eurocode/filter.hpp), so FE peaks are held against the limit as the modal truncation is.
  std::vector<std::size_t> acc_cols;
  for (std::size_t k = 0; k < res.history.columns.size(); ++k)
    if (res.history.columns[k].rfind(std::string(metric_name::raw_acceleration) + "@x=", 0) == 0) acc_cols.push_back(k);
  for (std::size_t s = 0; s < m.sections.size(); ++s) {
    SectionMetrics& sm = m.sections[s];
    sm.raw_acceleration_ms2 = res.sections[s].max_abs_acceleration_ms2;
    sm.deck_acceleration_ms2 =
        eurocode::filtered_peak(res.history, res.history.columns[acc_cols[s]], p.cutoff_of(g.variant), true);
    sm.displacement_m = res.sections[s].max_abs_displacement_m;
    sm.bending_moment_Nm = res.sections[s].max_abs_bending_moment_Nm;
    if (c.bridge.has_torsion())
      other_lines(res.history, res.history.columns[acc_cols[s]].substr(metric_name::raw_acceleration.size() + 3),
                  p.cutoff_of(g.variant), track_eccentricities_m(c)[static_cast<std::size_t>(g.loaded_track)], c, sm);
    sm.shear_N = res.sections[s].max_abs_shear_N;
  }
  for (SupportMetrics& r : m.supports)
    r.max_reaction_N = res.supports.at(static_cast<std::size_t>(r.support)).max_reaction_N,
    r.min_reaction_N = res.supports.at(static_cast<std::size_t>(r.support)).min_reaction_N;
  for (VehicleMetrics& v : m.vehicles) {
    v.body_acceleration_ms2 = res.vehicles[v.vehicle].max_abs_body_acceleration_ms2;
    if (v.bogie_acceleration_ms2) v.bogie_acceleration_ms2 = res.vehicles[v.vehicle].max_abs_bogie_acceleration_ms2;
  }
  // Contact extremes: the engine's own (PassageResult::wheels), over the zone simulate reports —
  // on the running beam outside its end transitions, which are numerical buffers.
  for (WheelMetrics& w : m.wheels) {
    w.min_contact_force_N = res.wheels[w.wheel].min_contact_force_N;
    w.max_contact_force_N = res.wheels[w.wheel].max_contact_force_N;
  }
  if (m.contact_loss) m.contact_loss = res.contact_loss.occurred;
  // The rails' twist over 3 m (issue 40): rails at e ± s/2 differ by s·φ, so their twist is s·Δφ.
  if (m.deck_twist_m) m.deck_twist_m = c.gauge_m * res.max_twist_3m_rad;
  return m;
}

// A modal passage's metrics record: the truncation at the cut-off is its band limit.
CaseMetrics modal_metrics(const Prepared& p, const Case& cs, const eurocode::ModalPassageResult& res) {
  const Campaign& c = *p.campaign;
  CaseMetrics m = metrics_layout(c, c.groups[cs.group], nullptr);
  for (std::size_t s = 0; s < m.sections.size(); ++s) {
    m.sections[s].deck_acceleration_ms2 = res.sections[s].max_abs_acceleration_ms2;
    m.sections[s].displacement_m = res.sections[s].max_abs_displacement_m;
    m.sections[s].bending_moment_Nm = res.sections[s].max_abs_moment_Nm;
    m.sections[s].shear_N = res.sections[s].max_abs_shear_N;
    // A deck with torsion (issue 40): the other tracks, then the edges (modal_run_options' lines_m order).
    const std::vector<double>& lines = res.sections[s].line_acceleration_ms2;
    std::size_t l = 0;
    for (auto& track : m.sections[s].other_track_acceleration_ms2) track.second = lines.at(l++);
    for (auto& edge : m.sections[s].edge_acceleration_ms2) edge.second = lines.at(l++);
    if (l != lines.size()) throw std::logic_error("modal_metrics: the lines across the deck are not the metrics'");
  }
  for (SupportMetrics& r : m.supports)
    r.max_reaction_N = res.supports.at(static_cast<std::size_t>(r.support)).max_reaction_N,
    r.min_reaction_N = res.supports.at(static_cast<std::size_t>(r.support)).min_reaction_N;
  return m;
}

// The case's metrics from its record, or the exception being handled as its status: bad input
// rethrown; a non-finite or unbounded state "diverged" with the time, never a number
// (docs/reliability.md); other numerical outcomes (singular matrix, …) "failed" (style.md rule 9).
void set_metrics(const Prepared& p, const Case& cs, const CaseMetrics& m, CaseResult& r) {
  r.metrics = metric_columns(m);
  const auto& cols = p.case_columns[cs.group][cs.train];
  bool same = r.metrics.size() == cols.size();
  for (std::size_t k = 0; same && k < cols.size(); ++k) same = r.metrics[k].first == cols[k];
  if (!same) throw std::logic_error("case " + cs.key + ": its metrics are not its group's columns");
}
void set_error(CaseResult& r) {
  try {
    throw;
  } catch (const InputError&) {
    throw;
  } catch (const DivergenceError& e) {
    r.status = "diverged";
    r.message = e.what();
    r.metrics.clear();
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = e.what();
    r.metrics.clear();
  }
}

}  // namespace

std::optional<TorsionalMode> lowest_torsional_mode(const StructureModel& m, int n_modes) {
  if (m.deck_twist_mass().rows() == 0) return std::nullopt;
  const int n = std::min(n_modes, m.n_dofs() - 1);
  const ModalResult modes = compute_modes(m.stiffness(), m.mass(), n);
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    if (phi.dot(m.deck_twist_mass() * phi) > 0.5) return TorsionalMode{modes.frequencies_hz[static_cast<std::size_t>(k)], k + 1};
  }
  return std::nullopt;
}

eurocode::ModalRunOptions modal_run_options(const Campaign& c, const TrainGroup& g) {
  eurocode::ModalRunOptions mo;
  mo.sections_m = c.outputs.sections_m;
  mo.steps_per_period = g.modal.steps_per_period;
  mo.free_vibration_s = std::max(g.modal.free_vibration_s, free_vibration_floor_s(c, g.variant));
  mo.distribution = g.modal.distribution;
  mo.sleeper_spacing_m = c.track ? c.track->sleeper_spacing_m : 0.6;
  mo.shear = mo.reactions = true;  // issue 39 item 3
  if (c.bridge.has_torsion()) {    // issue 40: the other tracks and the edges, as metrics_layout lists them
    const std::vector<double> e = track_eccentricities_m(c);
    for (int k = 0; k < n_tracks(c); ++k)
      if (k != g.loaded_track) mo.lines_m.push_back(e[static_cast<std::size_t>(k)]);
    mo.lines_m.push_back(-c.deck_width_m / 2);
    mo.lines_m.push_back(c.deck_width_m / 2);
  }
  return mo;
}

CaseResult run_case(const Prepared& p, const Case& cs, bool keep_history) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[cs.group];
  const TrainEntry& train = g.trains[cs.train];
  CaseResult r;
  r.index = cs.index;
  r.key = cs.key;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    CaseMetrics metrics;
    if (g.solver == GroupSolver::modal) {
      eurocode::ModalPassageResult res;
      if (const auto& plan = p.modal_plan[static_cast<std::size_t>(cs.group)]) {
        res = plan->run(train.axles, cs.speed_m_per_s, keep_history);
      } else {
        eurocode::ModalRunOptions mo = modal_run_options(c, g);
        mo.keep_history = keep_history;
        res = eurocode::run_modal_passage(*p.modal[cs.group], train.axles, cs.speed_m_per_s, mo);
      }
      metrics = modal_metrics(p, cs, res);
      if (keep_history) r.history_csv = modal_history_csv(res, c.outputs.sections_m);
    } else {
      PassageResult res;
      if (g.solver == GroupSolver::moving_forces) {
        res = run_moving_force_passage(p.fe_of(g), moving_force_input(p, cs), true);
      } else {
        res = run_interaction_passage(p.fe_of(g), *p.multibody[cs.group][cs.train], interaction_input(p, cs), true);
      }
      metrics = passage_metrics(p, cs, res);
      if (c.outputs.keep_histories || keep_history) r.history_csv = history_csv(res.history);
    }
    set_metrics(p, cs, metrics, r);
  } catch (...) {
    set_error(r);
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

// The class of cases that may share a block (blockable is equality of it): the group, and for interaction
// the train and speed too.
std::tuple<int, int, double> block_class(const Prepared& p, const Case& c) {
  if (p.campaign->groups[c.group].solver == GroupSolver::interaction) return {c.group, c.train, c.speed_m_per_s};
  return {c.group, -1, 0.0};
}

}  // namespace

bool blockable(const Prepared& p, const Case& a, const Case& b) {
  // Interaction: one step matrix per train and speed; moving forces: one model and time step, any train and
  // speed; modal (issue 41): one basis, each case run alone in turn, stored with its block in one commit.
  return block_class(p, a) == block_class(p, b);
}

std::vector<CaseResult> run_case_block(const Prepared& p, const std::vector<const Case*>& block, bool keep_history) {
  std::vector<CaseResult> out(block.size());
  const GroupSolver solver = p.campaign->groups[block[0]->group].solver;
  if (block.size() == 1 || (solver != GroupSolver::interaction && solver != GroupSolver::moving_forces)) {
    for (std::size_t k = 0; k < block.size(); ++k) out[k] = run_case(p, *block[k], keep_history);
    return out;
  }
  for (const Case* c : block)
    if (!blockable(p, *block[0], *c)) throw std::logic_error("run_case_block: cases that do not share a step matrix");
  const Case& first = *block[0];
  const StructureModel& model = p.fe_of(p.campaign->groups[first.group]);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < block.size(); ++k) {
    out[k].index = block[k]->index;
    out[k].key = block[k]->key;
  }
  // Each case's passage, or the exception it ended with.
  std::vector<std::pair<PassageResult, std::exception_ptr>> res(block.size());
  try {
    if (solver == GroupSolver::interaction) {
      std::vector<InteractionInput> in;
      for (const Case* c : block) in.push_back(interaction_input(p, *c));
      auto r = run_interaction_passages(model, *p.multibody[first.group][first.train], in, true);
      for (std::size_t k = 0; k < r.size(); ++k) res[k] = {std::move(r[k].result), r[k].error};
    } else {
      std::vector<PassageInput> in;
      for (const Case* c : block) in.push_back(moving_force_input(p, *c));
      auto r = run_moving_force_passages(model, in, true);
      for (std::size_t k = 0; k < r.size(); ++k) res[k] = {std::move(r[k].result), r[k].error};
    }
  } catch (...) {
    for (auto& r : out) set_error(r);  // the block's own failure (rethrows bad input)
    return out;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool keep = p.campaign->outputs.keep_histories || keep_history;
  for (std::size_t k = 0; k < block.size(); ++k) {
    CaseResult& r = out[k];
    try {
      if (res[k].second) std::rethrow_exception(res[k].second);
      set_metrics(p, *block[k], passage_metrics(p, *block[k], res[k].first), r);
      if (keep) r.history_csv = history_csv(res[k].first.history);
    } catch (...) {
      set_error(r);
    }
    r.wall_time_s = wall / static_cast<double>(block.size());
  }
  return out;
}

std::vector<std::vector<const Case*>> form_blocks(const Prepared& p, const std::vector<const Case*>& todo, int block_size) {
  // Each class's cases in todo's order, cut every block_size; the blocks in the order of their first case
  // (the greedy scan's blocks, found in O(n log n): a 70 000-case modal study spent seconds in the scan).
  const std::size_t k = static_cast<std::size_t>(std::max(1, block_size));
  std::vector<std::vector<std::size_t>> blocks;                 // indices into todo
  std::map<std::tuple<int, int, double>, std::size_t> filling;  // a class's block being filled, in `blocks`
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const auto cls = block_class(p, *todo[i]);
    auto it = filling.find(cls);
    if (it == filling.end() || blocks[it->second].size() >= k) {
      blocks.push_back({i});
      filling[cls] = blocks.size() - 1;
    } else {
      blocks[it->second].push_back(i);
    }
  }
  std::vector<std::vector<const Case*>> out;
  out.reserve(blocks.size());
  for (const auto& b : blocks) {
    std::vector<const Case*> cases;
    for (std::size_t i : b) cases.push_back(todo[i]);
    out.push_back(std::move(cases));
  }
  return out;
}

std::vector<CaseResult> run_cases_in_blocks(const Prepared& p, const std::vector<Case>& cases, bool keep_history) {
  std::vector<const Case*> todo;
  for (const Case& c : cases) todo.push_back(&c);
  std::vector<CaseResult> out(cases.size());
  for (const auto& b : form_blocks(p, todo, default_block_size)) {
    std::vector<CaseResult> r = run_case_block(p, b, keep_history);
    for (std::size_t k = 0; k < b.size(); ++k) out[static_cast<std::size_t>(b[k] - cases.data())] = std::move(r[k]);
  }
  return out;
}

void order_longest_first(std::vector<const Case*>& todo) {
  std::stable_sort(todo.begin(), todo.end(), [](const Case* a, const Case* b) { return a->speed_m_per_s < b->speed_m_per_s; });
}

namespace {

// The relative cost per case of a case in a block of k (bench/RESULTS.md issue 20, interaction blocks on
// the seed model: 16.6, 10.4, 6.59, 4.64, 3.97 ns per DOF-step per case at k = 1, 2, 4, 8, 16), linear in
// log2 k between them. Only the schedule's estimate: which block runs where changes no result.
double tail_block_case_cost(std::size_t k) {
  static constexpr double cost[] = {16.6, 10.4, 6.59, 4.64, 3.97};
  const double l = std::log2(static_cast<double>(std::max<std::size_t>(1, k)));
  if (l >= 4) return cost[4];
  const int i = static_cast<int>(l);
  return cost[i] + (l - i) * (cost[i + 1] - cost[i]);
}

// The longest thread's time, estimated, when n_threads take the blocks in order, each the next block as
// it becomes free (the case loop's dynamic schedule): a case's passage lasts ∝ 1 / its speed (the same
// train over the same bridge and track; a modal case or a speed of 0 counts as 1).
double tail_estimated_makespan(const std::vector<std::vector<const Case*>>& blocks, int n_threads) {
  std::priority_queue<double, std::vector<double>, std::greater<double>> free_at;
  for (int t = 0; t < n_threads; ++t) free_at.push(0.0);
  double longest = 0.0;
  for (const auto& b : blocks) {
    double cost = 0.0;
    for (const Case* c : b) cost += c->speed_m_per_s > 0 ? 1.0 / c->speed_m_per_s : 1.0;
    const double end = free_at.top() + cost * tail_block_case_cost(b.size());
    free_at.pop();
    free_at.push(end);
    longest = std::max(longest, end);
  }
  return longest;
}

}  // namespace

std::vector<std::vector<const Case*>> blocks_for_threads(const Prepared& prepared, const std::vector<const Case*>& todo,
                                                         int n_threads, int block_size) {
  // The default block size shrinks (halving) until there are at least two blocks per thread, so that a
  // small campaign still keeps every thread busy; an explicit size is taken as given. Results do not
  // depend on it (each case is bit-identical to it alone).
  int k = block_size < 1 ? default_block_size : block_size;
  auto blocks = form_blocks(prepared, todo, k);
  while (block_size < 1 && k > 1 && blocks.size() < 2 * static_cast<std::size_t>(std::max(1, n_threads))) {
    k = (k + 1) / 2;
    blocks = form_blocks(prepared, todo, k);
  }
  // The tail (issue 41): 5 blocks of 16 on 2 threads leave one thread idle through the last block. The
  // last block is halved (its first half, then its second, in its order) while that shortens the
  // estimated longest thread: a block of 8 costs more per case than one of 16, so only where an idle
  // thread takes the other half.
  while (block_size < 1 && n_threads > 1 && !blocks.empty() && blocks.back().size() > 1) {
    auto split = blocks;
    std::vector<const Case*>& last = split.back();
    std::vector<const Case*> second(last.begin() + static_cast<std::ptrdiff_t>((last.size() + 1) / 2), last.end());
    last.resize((last.size() + 1) / 2);
    split.push_back(std::move(second));
    if (!(tail_estimated_makespan(split, n_threads) < tail_estimated_makespan(blocks, n_threads))) break;
    blocks = std::move(split);
  }
  return blocks;
}

namespace {

// The finished blocks wait here for the store, one block stored at a time: a thread that finds the store
// busy goes back to its cases instead of waiting its turn (issue 41: a block of 16 modal cases took about
// 9 ms to compute and 3 ms to store, and the two threads queued behind each other's stores). Once
// max_waiting blocks wait, a thread waits for the store and stores them, so memory stays bounded. A
// ticker thread hands the store an empty block every store_tick_s (StoreBlock), so that a batch the store
// holds open is committed in time even while no block finishes (an interaction block can take minutes).
class StoreQueue {
 public:
  StoreQueue(const StoreBlock& store, std::atomic<bool>& abort_loop, std::size_t max_waiting)
      : store_(store), abort_loop_(abort_loop), max_waiting_(max_waiting), ticker_([this] { tick_until_stopped(); }) {}
  ~StoreQueue() { stop_ticker(); }
  StoreQueue(const StoreQueue&) = delete;
  StoreQueue& operator=(const StoreQueue&) = delete;
  void push(const std::vector<const Case*>& cases, std::vector<CaseResult>&& results) {
    std::size_t n;
    {
      const std::lock_guard<std::mutex> q(queue_mutex_);
      waiting_.emplace_back(&cases, std::move(results));
      n = waiting_.size();
    }
    std::unique_lock<std::mutex> s(store_mutex_, std::defer_lock);
    if (n > max_waiting_) s.lock();
    else if (!s.try_lock()) return;  // another thread is storing: it takes this block too
    store_waiting();
  }
  // After the loop: every block still waiting (or pushed while the last store ran) is stored.
  std::string drain() {
    stop_ticker();
    const std::lock_guard<std::mutex> s(store_mutex_);
    store_waiting();
    return error_;
  }

 private:
  void stop_ticker() {
    {
      const std::lock_guard<std::mutex> l(tick_mutex_);
      stopping_ = true;
    }
    tick_cv_.notify_all();
    if (ticker_.joinable()) ticker_.join();
  }
  void tick_until_stopped() {
    std::unique_lock<std::mutex> l(tick_mutex_);
    while (!tick_cv_.wait_for(l, std::chrono::duration<double>(store_tick_s), [this] { return stopping_; })) {
      l.unlock();
      {
        const std::unique_lock<std::mutex> s(store_mutex_, std::try_to_lock);  // busy: that store commits
        if (s.owns_lock()) {
          store_waiting();
          call_store({}, {});
        }
      }
      l.lock();
    }
  }
  void call_store(const std::vector<const Case*>& cases, const std::vector<CaseResult>& results) {  // store_mutex_ held
    if (!error_.empty()) return;  // after a failed store nothing more is stored
    try {
      store_(cases, results);
    } catch (const std::exception& e) {
      error_ = e.what();
      abort_loop_.store(true);
    }
  }
  void store_waiting() {  // store_mutex_ held
    for (;;) {
      std::pair<const std::vector<const Case*>*, std::vector<CaseResult>> next;
      {
        const std::lock_guard<std::mutex> q(queue_mutex_);
        if (waiting_.empty()) return;
        next = std::move(waiting_.front());
        waiting_.pop_front();
      }
      call_store(*next.first, next.second);  // a block's cases together, in the block's order
    }
  }
  const StoreBlock& store_;
  std::atomic<bool>& abort_loop_;
  const std::size_t max_waiting_;
  std::mutex queue_mutex_, store_mutex_;
  std::deque<std::pair<const std::vector<const Case*>*, std::vector<CaseResult>>> waiting_;
  std::string error_;
  std::mutex tick_mutex_;
  std::condition_variable tick_cv_;
  bool stopping_ = false;
  std::thread ticker_;  // last: started once everything it uses is built
};

}  // namespace

std::string run_case_loop(const Prepared& prepared, const std::vector<const Case*>& todo, int n_threads, const StoreBlock& store,
                          int block_size) {
  std::atomic<bool> abort_loop{false};
  bool input_error = false;
  std::string input_error_ptr, input_error_msg;
  const auto blocks = blocks_for_threads(prepared, todo, n_threads, block_size);
  const int n_blocks = static_cast<int>(blocks.size());
  StoreQueue queue(store, abort_loop, 4 * static_cast<std::size_t>(std::max(1, n_threads)));
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads)
  for (int i = 0; i < n_blocks; ++i) {
    if (stop_requested().load() || abort_loop.load()) continue;
    std::vector<CaseResult> r;
    try {
      r = run_case_block(prepared, blocks[i]);
    } catch (const InputError& e) {
#pragma omp critical(viaduct_campaign_input_error)
      {
        input_error = true;
        abort_loop.store(true);
        input_error_ptr = e.pointer();
        input_error_msg = std::string(e.what()).substr(e.pointer().size() + 2);
      }
      continue;
    }
    queue.push(blocks[i], std::move(r));
  }
  const std::string store_error = queue.drain();
  if (input_error) throw InputError(input_error_ptr, input_error_msg);
  return store_error;
}

}  // namespace viaduct::campaigns
