#include "campaigns/runner.hpp"

#include "engine/build_info.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "campaigns/aggregate.hpp"
#include "campaigns/case_metrics.hpp"
#include "campaigns/guards.hpp"
#include "eurocode/speed_range.hpp"
#include "campaigns/output_lock.hpp"
#include "campaigns/plan.hpp"
#include "campaigns/store.hpp"
#include "engine/divergence.hpp"
#include "engine/coupled_passage.hpp"
#include "input/json_input.hpp"
#include "input/units.hpp"
#include "model_file/model_json.hpp"
#include "engine/passage.hpp"
#include "eurocode/filter.hpp"
#include "psd/defects.hpp"
#include "psd/irregularity_input.hpp"
#include "psd/errors.hpp"
#include "input/output_safety.hpp"

namespace viaduct::campaigns {
namespace {

std::string label(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// A case's metrics record with the group's and train's shape, values zero: the columns every case of
// that (group, train) stores, whatever its outcome.
CaseMetrics metrics_layout(const Campaign& c, const TrainGroup& g, const TrainModel* mb) {
  CaseMetrics m;
  for (double x : c.outputs.sections_m) {
    SectionMetrics s;
    s.x_m = x;
    if (g.solver != GroupSolver::modal) s.raw_acceleration_ms2 = 0.0;
    m.sections.push_back(s);
  }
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
  p.acceleration_cutoff_hz = c.outputs.acceleration_cutoff_hz > 0 ? c.outputs.acceleration_cutoff_hz
                                                                  : eurocode::acceleration_cutoff_hz(c.n0_hz, c.n3_hz);
  // Bounds: each variant's FE model, modal bridge and cut-off (its own n0 and n3).
  const int nv = static_cast<int>(c.variants.size());
  p.variant_fe.resize(static_cast<std::size_t>(nv));
  p.variant_bare.resize(static_cast<std::size_t>(nv));
  p.variant_cutoff_hz.assign(static_cast<std::size_t>(nv), p.acceleration_cutoff_hz);
  for (int v = 1; v < nv; ++v) {
    try {
      p.variant_fe[v] = std::make_unique<StructureModel>(StructureModel::build(variant_bridge(c, v), variant_track(c, v)));
      p.variant_bare[v] = std::make_unique<StructureModel>(
          StructureModel::build(modal_bridge(variant_bridge(c, v), variant_track(c, v)), std::nullopt));
    } catch (const std::invalid_argument& e) {
      throw InputError("/bounds", std::string("found a bridge variant the FE engine rejects: ") + e.what());
    }
    if (!(c.outputs.acceleration_cutoff_hz > 0))
      p.variant_cutoff_hz[v] = eurocode::acceleration_cutoff_hz(c.variant_n0_hz[v], c.variant_n3_hz[v]);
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

// Group gi: its modal basis, its trains' multibody models, and the metric columns of its cases.
void prepare_group(const Campaign& c, std::size_t gi, Prepared& p) {
  const TrainGroup& g = c.groups[gi];
  const std::string gp = "/trains/" + std::to_string(g.source_index);
  if (g.solver == GroupSolver::modal) {
    eurocode::ModalBasisOptions bo;
    bo.cutoff_hz = g.modal.cutoff_hz;
    bo.n_modes = g.modal.n_modes;
    bo.damping = eurocode::ModalDamping::uniform;
    bo.damping_ratio = g.modal.damping_ratio;
    try {
      p.modal[gi] = std::make_unique<eurocode::ModalBasis>(eurocode::build_modal_basis(p.bare_of(g.variant), bo));
    } catch (const std::invalid_argument& e) {
      throw InputError(gp + "/modal", std::string("found options the modal solver rejects: ") + e.what());
    }
  }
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
  p->multibody.resize(c.groups.size());
  p->case_columns.resize(c.groups.size());
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi) prepare_group(c, gi, *p);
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
  out.history_every = 1;  // the band limit needs every step
  return out;
}

PassageInput moving_force_input(const Prepared& p, const Case& cs) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[cs.group];
  PassageInput in;
  in.bridge = variant_bridge(c, g.variant);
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
  if (c.start_on_track) in.start_x_m = on_track_start_x_m(p.fe_of(g.variant), *p.multibody[cs.group][cs.train]);
  return in;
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
  }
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
  }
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

eurocode::ModalRunOptions modal_run_options(const Campaign& c, const TrainGroup& g) {
  eurocode::ModalRunOptions mo;
  mo.sections_m = c.outputs.sections_m;
  mo.steps_per_period = g.modal.steps_per_period;
  mo.free_vibration_s = std::max(g.modal.free_vibration_s, free_vibration_floor_s(c, g.variant));
  mo.distribution = g.modal.distribution;
  mo.sleeper_spacing_m = c.track ? c.track->sleeper_spacing_m : 0.6;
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
      eurocode::ModalRunOptions mo = modal_run_options(c, g);
      mo.keep_history = keep_history;
      const auto res = eurocode::run_modal_passage(*p.modal[cs.group], train.axles, cs.speed_m_per_s, mo);
      metrics = modal_metrics(p, cs, res);
      if (keep_history) r.history_csv = modal_history_csv(res, c.outputs.sections_m);
    } else {
      PassageResult res;
      if (g.solver == GroupSolver::moving_forces) {
        res = run_moving_force_passage(p.fe_of(g.variant), moving_force_input(p, cs), true);
      } else {
        res = run_interaction_passage(p.fe_of(g.variant), *p.multibody[cs.group][cs.train], interaction_input(p, cs), true);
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

bool blockable(const Prepared& p, const Case& a, const Case& b) {
  if (a.group != b.group) return false;
  switch (p.campaign->groups[a.group].solver) {
    case GroupSolver::interaction: return a.train == b.train && a.speed_m_per_s == b.speed_m_per_s;
    case GroupSolver::moving_forces: return true;  // one model and time step: any train and speed
    default: return false;
  }
}

std::vector<CaseResult> run_case_block(const Prepared& p, const std::vector<const Case*>& block) {
  std::vector<CaseResult> out(block.size());
  const GroupSolver solver = p.campaign->groups[block[0]->group].solver;
  if (block.size() == 1 || (solver != GroupSolver::interaction && solver != GroupSolver::moving_forces)) {
    for (std::size_t k = 0; k < block.size(); ++k) out[k] = run_case(p, *block[k]);
    return out;
  }
  for (const Case* c : block)
    if (!blockable(p, *block[0], *c)) throw std::logic_error("run_case_block: cases that do not share a step matrix");
  const Case& first = *block[0];
  const StructureModel& model = p.fe_of(p.campaign->groups[first.group].variant);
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
  const bool keep = p.campaign->outputs.keep_histories;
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
  std::vector<std::vector<const Case*>> blocks;
  std::vector<bool> taken(todo.size(), false);
  for (std::size_t i = 0; i < todo.size(); ++i) {
    if (taken[i]) continue;
    std::vector<const Case*> b{todo[i]};
    taken[i] = true;
    for (std::size_t j = i + 1; j < todo.size() && static_cast<int>(b.size()) < block_size; ++j)
      if (!taken[j] && blockable(p, *todo[i], *todo[j])) {
        b.push_back(todo[j]);
        taken[j] = true;
      }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

void order_longest_first(std::vector<const Case*>& todo) {
  std::stable_sort(todo.begin(), todo.end(), [](const Case* a, const Case* b) { return a->speed_m_per_s < b->speed_m_per_s; });
}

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
  return blocks;
}

std::string run_case_loop(const Prepared& prepared, const std::vector<const Case*>& todo, int n_threads,
                          const std::function<void(const Case&, const CaseResult&)>& store, int block_size) {
  std::atomic<bool> abort_loop{false};
  bool input_error = false;
  std::string input_error_ptr, input_error_msg, store_error;
  const auto blocks = blocks_for_threads(prepared, todo, n_threads, block_size);
  const int n_blocks = static_cast<int>(blocks.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads)
  for (int i = 0; i < n_blocks; ++i) {
    if (stop_requested().load() || abort_loop.load()) continue;
    std::vector<CaseResult> r;
    try {
      r = run_case_block(prepared, blocks[i]);
    } catch (const InputError& e) {
#pragma omp critical(viaduct_campaign_store)
      {
        input_error = true;
        abort_loop.store(true);
        input_error_ptr = e.pointer();
        input_error_msg = std::string(e.what()).substr(e.pointer().size() + 2);
      }
      continue;
    }
    // A block's cases are stored together, in the block's order.
#pragma omp critical(viaduct_campaign_store)
    {
      try {
        for (std::size_t k = 0; k < r.size() && store_error.empty(); ++k) store(*blocks[i][k], r[k]);
      } catch (const std::exception& e) {
        store_error = e.what();
        abort_loop.store(true);
      }
    }
  }
  if (input_error) throw InputError(input_error_ptr, input_error_msg);
  return store_error;
}

namespace {

extern "C" void on_stop_signal(int) { stop_requested().store(true); }

// Progress on stderr: a redrawn bar on a terminal, a plain line every 10 s (and at the end) otherwise.
class Progress {
 public:
  // what: "" for a whole run, "shard 1/3" for a shard (its lines say so).
  Progress(std::size_t total, std::size_t already, bool quiet, const std::string& what = "")
      : total_(total),
        done_(already),
        start_done_(already),
        quiet_(quiet),
        tty_(isatty(fileno(stderr)) != 0),
        what_(what.empty() ? "" : what + ": "),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}
  void tick() {
    ++done_;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (quiet_) return;
    if ((tty_ && since > 0.2) || (!tty_ && since > 10.0) || done_ == total_) {
      last_ = now;
      print(now);
    }
  }
  // Ends a terminal's bar line; also when the case loop throws, so that the error starts a line.
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void finish() {
    if (!quiet_ && tty_ && !finished_) std::fputc('\n', stderr);
    finished_ = true;
  }

 private:
  void print(std::chrono::steady_clock::time_point now) {
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = el > 0 ? (done_ - start_done_) / el * 60.0 : 0.0;  // cases per minute
    const double eta = rate > 0 ? (total_ - done_) / rate * 60.0 : 0.0;
    const int m = static_cast<int>(eta / 60), s = static_cast<int>(eta) % 60;
    if (tty_) {
      const int width = 30, fill = total_ ? static_cast<int>(width * done_ / total_) : width;
      std::fprintf(stderr, "\r%s[%s%s] %zu/%zu cases  %.1f/min  ETA %d:%02d ", what_.c_str(), std::string(fill, '#').c_str(),
                   std::string(width - fill, '.').c_str(), done_, total_, rate, m, s);
    } else {
      std::fprintf(stderr, "viaduct run: %s%zu/%zu cases, %.1f cases/min, ETA %d:%02d\n", what_.c_str(), done_, total_, rate, m,
                   s);
    }
    std::fflush(stderr);
  }
  std::size_t total_, done_, start_done_;
  bool quiet_, tty_;
  bool finished_ = false;
  std::string what_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

int exit_status_of_current_error(const char* activity) {
  try {
    throw;
  } catch (const InputError& e) {
    std::cerr << "viaduct: input error at " << e.printed_pointer() << ": " << e.message() << "\n";
    return 2;
  } catch (const StoreConflict& e) {
    std::cerr << "viaduct: " << printable(e.what(), true) << "\n";
    return 2;
  } catch (const FieldError& e) {
    std::cerr << "viaduct: input error at " << e.input_error("").printed_pointer() << ": " << printable(e.message(), true)
              << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "viaduct: input error: " << printable(e.what(), true) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "viaduct: " << activity << " failed: " << printable(e.what(), true) << "\n";
    return 3;
  }
}

// The verdict takes the largest value a rerun found (issue 38): a rerun that reads more — within its
// tolerance or not — raises the verdict's value to what it implies, `value` × refined/case_value (a verdict
// on a statistic scales with its governing case). Its status is the callers' to decide.
static void take_larger(eurocode::Verdict& v, double refined, double case_value, const std::string& what) {
  if (!(refined > case_value) || !(case_value > 0)) return;
  const double implied = v.value * refined / case_value;
  if (!(implied > v.value)) return;
  v.note =
      (v.note.empty() ? "" : v.note + "; ") + "the value is that of the " + what + " (" + format_number(v.value, 4) + " before)";
  v.value = implied;
  if (v.limit > 0) v.utilisation = v.value / v.limit;
}

// summary.json convergence, and a warning for each check its refinement changed by more than the
// tolerance (or left without a result): the run is then not resolved for that check, the title page says
// so, and a pass of that check becomes "unresolved" (a fail stays a fail): never a pass the time step or
// the mesh cannot stand behind.
static void add_convergence(Summary& s, const nlohmann::json& check) {
  nlohmann::json& summary = s.json;
  summary["convergence"] = check;
  if (!check.is_object() || !check.contains("checks")) return;
  bool changed = false;
  for (const auto& c : check["checks"]) {
    // Within the tolerance but above the limit is no pass either: the refined run is the better estimate.
    const auto verdict = std::find_if(s.verdicts.begin(), s.verdicts.end(),
                                      [&](const eurocode::Verdict& v) { return v.id == c.value("check", ""); });
    const bool above_limit = verdict != s.verdicts.end() && verdict->status == eurocode::CheckStatus::pass &&
                             c.contains("refined_value") && c["refined_value"].get<double>() > verdict->limit;
    if (verdict != s.verdicts.end() && c.contains("refined_value") && c.contains("value") &&
        verdict->status != eurocode::CheckStatus::fail) {
      take_larger(*verdict, c["refined_value"].get<double>(), c["value"].get<double>(), "rerun with dt/2 and halved elements");
      changed = true;
    }
    if (c.value("converged", false) && !above_limit) continue;
    if (verdict != s.verdicts.end() && verdict->status == eurocode::CheckStatus::pass) {
      verdict->status = eurocode::CheckStatus::unresolved;
      verdict->note = (verdict->note.empty() ? "" : verdict->note + "; ") + std::string("its governing case ") +
                      c.value("case", "") +
                      (above_limit && c.value("converged", false) ? " exceeds the limit under dt/2 and halved elements"
                                                                  : " is not converged under dt/2 and halved elements") +
                      " (summary.json convergence)";
      changed = true;
    }
    const std::string what =
        c.value("status", "") != "ok" ? "gave no result (" + c.value("status", "") + ": " + c.value("message", "") + ")"
        : c.value("converged", false) ? "gives " + format_number(c["refined_value"].get<double>(), 4) + ", above the limit " +
                                            format_number(verdict->limit, 4)
                                      : "changes by " + format_number(100.0 * c.value("relative_change", 0.0), 3) +
                                            " % (more than " + format_number(100.0 * convergence_tolerance, 3) + " %)";
    summary["warnings"].push_back(
        {{"scope", "convergence/" + c.value("check", "")},
         {"message", "the governing case " + c.value("case", "") + " of " + c.value("check", "") +
                         " rerun with dt/2 and halved "
                         "elements " +
                         what + ": the time step or the mesh does not resolve it; refine solver.dt_s or the elements"}});
  }
  if (changed) {
    s.record_outcome();
  }
}

static nlohmann::json run_provenance_of(const Campaign& campaign, const Summary& summary, int threads, const RunOptions& opt) {
  nlohmann::json p = run_provenance(threads, opt.ranks);
  if (opt.shards > 0) p["shards"] = opt.shards;
  p["input_hash"] = campaign.hash;
  const nlohmann::json& s = summary.json;
  p["n_warnings"] = s.contains("warnings") && s["warnings"].is_array() ? s["warnings"].size() : 0;
  p["n_failed"] = s.value("n_failed", 0);
  p["n_diverged"] = s.value("n_diverged", 0);
  return p;
}

void refuse_repair_without_resume(const RunOptions& opt) {
  if (opt.repair && !opt.resume)
    throw InputError("--repair",
                     "found --repair without --resume, expected --resume --repair (a repair keeps the "
                     "store's sound cases and runs the others again)");
}

void report_repair(const std::string& dir, const std::string& what) {
  // Printed even with --quiet: the store was rebuilt, the damaged file set aside.
  std::fprintf(stderr, "viaduct run: %s\n",
               printable(what.empty() ? dir + "/results.sqlite: nothing to repair (no store, or a sound one)" : what).c_str());
}

namespace {

// max_cases against the campaign's cases, and (adaptive sampling) against its largest stage, before
// anything is built.
void check_case_count(const Campaign& campaign, const std::vector<Case>& cases, const RunOptions& opt,
                      const PipelineSteps& steps) {
  const AdaptiveSampling& ad = campaign.uncertain.adaptive;
  if (!ad.enabled) return;
  // The stages run one after another on this process: shards and MPI ranks could not agree on them.
  if (!steps.what.empty() || opt.ranks > 1)
    throw InputError("/uncertain/adaptive", std::string("found adaptive sampling with ") +
                                                (opt.ranks > 1 ? "MPI ranks" : "--shard") +
                                                ", expected one process (give a fixed \"samples\" to spread a study)");
  // max_cases holds for the largest stage, checked before the first one runs.
  std::size_t per_run = 0;
  for (const Case& k : cases) per_run += campaign.groups[static_cast<std::size_t>(k.group)].run >= 0;
  per_run /= std::max<std::size_t>(1, campaign.uncertain.runs.size());
  const std::size_t most = cases.size() - per_run * campaign.uncertain.runs.size() + per_run * ad.max_samples;
  if (most > static_cast<std::size_t>(campaign.max_cases) && !opt.force)
    throw InputError("/max_cases", "found " + std::to_string(campaign.max_cases) + " while max_samples = " +
                                       std::to_string(ad.max_samples) + " expands to " + std::to_string(most) +
                                       " cases, expected at least that many (raise max_cases or pass --force)");
}

// SIGINT/SIGTERM while it lives: no new case starts, the finished ones are kept, and the exports are
// never left half-done (stop_requested()); the previous handlers come back when it goes.
// Nested (an adaptive study's stages inside the study's own): only the outermost clears the flag and
// installs the handlers, so that a signal between two stages is not forgotten by the next (issue 38).
class StopOnSignals {
 public:
  StopOnSignals() : outermost_(depth()++ == 0) {
    if (!outermost_) return;
    stop_requested().store(false);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopOnSignals() {
    --depth();
    if (!outermost_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  static std::atomic<int>& depth() {
    static std::atomic<int> d{0};
    return d;
  }
  bool outermost_;
  struct sigaction old_int_ {
  }, old_term_{};
};

// The selected cases the store has not finished, longest first.
std::vector<const Case*> cases_to_run(const std::vector<const Case*>& selected, const Store& store) {
  const std::set<std::string> done = store.finished_keys();
  std::vector<const Case*> todo;
  for (const Case* c : selected)
    if (!done.count(c->key)) todo.push_back(c);
  order_longest_first(todo);
  return todo;
}

// The case loop over `todo`, each result stored as it comes (the scale-out hook's loop where one is
// given: campaigns/mpi_runner.cpp); its wall time.
double run_cases(const Prepared& prepared, const std::vector<const Case*>& todo, std::size_t n_selected, Store& store,
                 const RunOptions& opt, const PipelineSteps& steps, int n_threads) {
  Progress progress(n_selected, n_selected - todo.size(), opt.quiet, steps.what);
  std::string store_error;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t n_stored = 0;
  const auto store_result = [&](const Case& c, const CaseResult& r) {
    store.insert(c, *prepared.campaign, r);
    progress.tick();
    if (opt.on_case_stored) opt.on_case_stored(++n_stored, todo.size());
  };
  if (opt.case_loop) opt.case_loop(prepared, todo, store_result);
  else store_error = run_case_loop(prepared, todo, n_threads, store_result, opt.block);
  progress.finish();
  if (!store_error.empty())
    throw std::runtime_error("results.sqlite: " + store_error + " (every finished case is kept; continue with " +
                             steps.resume_hint + ")");
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_pipeline(const nlohmann::json& root, const RunOptions& opt, const PipelineSteps& steps) {
  try {
    if (opt.output_dir.empty()) throw InputError("", "no output folder given, expected -o DIR");
    refuse_repair_without_resume(opt);
    const Campaign campaign = parse_campaign(root, opt.base_dir);
    const std::size_t n_cases = count_cases(campaign);
    if (n_cases > static_cast<std::size_t>(campaign.max_cases) && !opt.force)
      throw InputError("/max_cases", "found " + std::to_string(campaign.max_cases) + " while the campaign expands to " +
                                         std::to_string(n_cases) +
                                         " cases, expected at least that many (raise max_cases or pass --force)");
    // Cases, time, memory and disk before anything is built (campaigns/plan.hpp): an absurd campaign
    // needs --force, one this machine cannot hold is refused.
    refuse_absurd_plan(plan_campaign(campaign, opt.threads, opt.output_dir, opt.block), opt.force);
    const std::vector<Case> cases = expand_cases(campaign);
    check_case_count(campaign, cases, opt, steps);
    std::vector<const Case*> selected;
    if (steps.select) selected = steps.select(cases);
    else
      for (const auto& c : cases) selected.push_back(&c);
    const std::unique_ptr<Prepared> prepared = prepare(campaign);

    const std::filesystem::path dir(opt.output_dir);
    std::filesystem::create_directories(dir);
    const OutputLock lock(dir);  // a second runner on this folder is refused, never interleaved
    if (steps.after_lock) steps.after_lock(dir);
    if (opt.repair) report_repair(opt.output_dir, repair_store(dir, campaign, selected, selected.size()));
    Store store(dir, campaign, selected.size(), opt.resume);
    if (steps.after_store) steps.after_store(dir);
    const std::vector<const Case*> todo = cases_to_run(selected, store);

    const int n_threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    if (!opt.quiet) {
      const std::string counted = steps.what.empty() ? std::to_string(selected.size()) + " cases"
                                                     : steps.what + ": " + std::to_string(selected.size()) + " of " +
                                                           std::to_string(cases.size()) + " cases";
      std::fprintf(stderr, "viaduct run: %s — %s (%zu to run) on %d thread%s → %s\n", printable(campaign.name).c_str(),
                   counted.c_str(), todo.size(), n_threads, n_threads == 1 ? "" : "s", opt.output_dir.c_str());
    }
    const StopOnSignals stop_on_signals;  // from here until the exports are written
    const double wall_s = run_cases(*prepared, todo, selected.size(), store, opt, steps, n_threads);
    const PipelineRun run{campaign, cases, selected, *prepared, store, todo.size(), wall_s, n_threads};
    return steps.exports(run);
  } catch (...) {
    return exit_status_of_current_error("run");
  }
}

// The uncertain runs' estimates under the verdicts (summary.json uncertainty, docs/uncertainty.md).
static std::string join_strings(const nlohmann::json& a) {
  std::string out;
  for (const auto& x : a) out += (out.empty() ? "" : ", ") + x.get<std::string>();
  return out;
}

// The run's outcome in one line, then each required check not made or not resolved, with how to make it
// (summary.json "missing_checks"): PASS only when every required check was made and passed.
static void print_outcome(const nlohmann::json& s) {
  const std::string outcome = s.value("outcome", "");
  const std::string planar = s.contains("not_checkable_in_planar_model") && !s["not_checkable_in_planar_model"].empty()
                                 ? " (not checkable in a planar model: " + join_strings(s["not_checkable_in_planar_model"]) + ")"
                                 : "";
  if (outcome == "pass")
    std::printf("  PASS of the checks made: every required check was made and passes%s\n", printable(planar).c_str());
  else if (outcome == "fail") std::printf("  FAIL: at least one check fails\n");
  else if (outcome == "incomplete") std::printf("  INCOMPLETE: required checks were not made — no pass (exit 1)\n");
  else if (outcome == "unresolved") std::printf("  NOT PASSED: a check is unresolved\n");
  if (!s.contains("missing_checks")) return;
  for (const auto& m : s["missing_checks"])
    std::printf("    %s (%s): %s\n      to make it: %s\n", printable(m.value("check", "")).c_str(), m.value("status", "").c_str(),
                printable(units_in_text(m.value("reason", ""))).c_str(), m.value("how", "").c_str());
}

static void print_uncertainty(const nlohmann::json& s) {
  if (!s.contains("uncertainty")) return;
  const nlohmann::json& u = s["uncertainty"];
  const int level = static_cast<int>(std::lround(u.value("confidence", 0.95) * 100));
  std::printf("  uncertain parameters: %zu runs (%s design, %d samples)\n", u.value("runs", std::size_t{0}),
              u.value("design", "").c_str(), u.value("samples", 0));
  for (const auto& c : u["checks"]) {
    const std::string id = printable(c.value("id", ""));
    if (c.value("status", "") != "ok") {
      std::printf("    %-42s %s\n", id.c_str(),
                  c.value("status", "") == "not_checked" ? "not checked (no run has a value for it)"
                                                         : "incomplete (a run has a failed or unfinished case)");
      continue;
    }
    std::printf("    %-42s P(exceed %.4g) = %.4g [%.4g, %.4g] (Wilson %d %%, %d of %d runs); %s %.4g [%.4g, %.4g]\n", id.c_str(),
                c["limit"].get<double>(), c["probability_of_exceedance"].get<double>(), c["wilson"][0].get<double>(),
                c["wilson"][1].get<double>(), level, c["n_exceeding"].get<int>(), c["n"].get<int>(),
                u.value("statistic", "").c_str(), c["characteristic"].get<double>(),
                c["characteristic_bootstrap"][0].get<double>(), c["characteristic_bootstrap"][1].get<double>());
  }
}

// summary.json speed_refinement (campaigns/guards.hpp), for the deck acceleration and the passenger comfort
// where they pass (a fail stays a fail): a peak its search raises by more than the tolerance, or above the
// limit, makes the pass "unresolved" — the speeds analysed do not resolve a resonance (EN 1991-2 6.4.6.2:
// smaller increments near resonant speeds).
// A searched peak above the limit is a result, not a doubt, where its curve is the checked value itself —
// the smooth rail's one realisation, or the statistic "max" (a rail realisation cannot exceed the maximum):
// the check fails there, with that value (a resonance at 259 km/h read 5.11 m/s² beside a verdict of 3.09).
// Elsewhere the curve follows one realisation, whose value the statistic over all may not reach: the
// verdict stays unresolved, its value the analysed one.
static void refined_above_limit(eurocode::Verdict& v, const nlohmann::json& w, const Campaign& c) {
  if (!w.contains("refined_value") || !(w["refined_value"].get<double>() > v.limit)) return;
  const std::string band = w.value("band", "");
  const bool smooth = band == "smooth" || std::any_of(c.irregularities.band_sets.begin(), c.irregularities.band_sets.end(),
                                                      [&](const auto& b) { return b.name == band && b.smooth; });
  if (!smooth && c.checks.statistic.kind != Statistic::Kind::max) return;
  v.status = eurocode::CheckStatus::fail;
  v.value = w["refined_value"].get<double>();
  v.utilisation = v.value / v.limit;
  eurocode::GoverningCase gc;
  gc.train = w.value("group", "") + "/" + w.value("train", "") + "/" + band;
  gc.speed_m_per_s = w["refined_speed_kmh"].get<double>() / 3.6;
  for (const TrainGroup& g : c.groups)
    if (g.name == w.value("group", "") && has_bounds(c)) gc.variant = c.variants[static_cast<std::size_t>(g.variant)].name;
  v.governing = gc;
  v.note += "; the value is the speed refinement's peak (its section is the largest of the sections recorded)";
}

// A passing deck acceleration whose FE case the damping fit under-reads (guards.hpp damping_bracket_check)
// is unresolved, with a warning.
static void add_damping_check(Summary& s, const Prepared& p, const std::vector<Case>& cases,
                              const std::vector<CaseResult>& results) {
  const auto v = std::find_if(s.verdicts.begin(), s.verdicts.end(), [](const eurocode::Verdict& x) {
    return x.id == "deck_acceleration" && x.status == eurocode::CheckStatus::pass;
  });
  if (v == s.verdicts.end()) return;
  const nlohmann::json check = damping_bracket_check(p, cases, results, v->value, v->limit);
  if (!check.is_object()) return;
  s.json["damping_check"] = check;
  if (check.contains("refined_value") && check.contains("value")) {
    // Its case is the FE groups' largest, not always the verdict's governing one: its own value counts.
    take_larger(*v, check["refined_value"].get<double>(), v->value, "damping-bracketing rerun");
    s.json["verdicts"] = eurocode::to_json(s.verdicts);
  }
  if (check.value("resolved", false)) return;
  const std::string modes = "[1, " + std::to_string(check["bracketing_rayleigh_modes"][1].get<int>()) + "]";
  const std::string what = check.contains("refined_value")
                               ? "reads " + format_number(check["refined_value"].get<double>(), 4) + " m/s^2 against " +
                                     format_number(check["value"].get<double>(), 4) + " with the fit at modes " +
                                     check["rayleigh_modes"].dump()
                               : "gave no result (" + check.value("status", "") + ": " + check.value("message", "") + ")";
  v->status = eurocode::CheckStatus::unresolved;
  v->note += "; its largest FE case " + check.value("case", "") + " with the Rayleigh damping fitted at modes " + modes +
             " (no kept mode damped above ζ) " + what + " (summary.json damping_check)";
  s.json["warnings"].push_back(
      {{"scope", "damping/deck_acceleration"},
       {"message", "the FE case " + check.value("case", "") + " with bridge.rayleigh_modes " + modes + " " + what +
                       ": the damping fit over-damps modes below the acceleration cut-off; set rayleigh_modes to " + modes +
                       " (EN 1991-2 6.4.6.3.1: the bridge's ζ for the modes kept) or check with the modal solver"}});
  s.record_outcome();
}

// A passing deck acceleration that the sections under-read (guards.hpp section_coverage_check): a fail where
// the rerun over the whole deck exceeds the limit in a case that decides the statistic, else unresolved,
// with a warning naming where the deck reads more.
static void add_section_check(Summary& s, const Prepared& p, const std::vector<Case>& cases,
                              const std::vector<CaseResult>& results) {
  const auto v = std::find_if(s.verdicts.begin(), s.verdicts.end(), [](const eurocode::Verdict& x) {
    return x.id == "deck_acceleration" && x.status == eurocode::CheckStatus::pass;
  });
  if (v == s.verdicts.end()) return;
  const nlohmann::json check = section_coverage_check(p, cases, results, v->value, v->limit);
  if (!check.is_object()) return;
  s.json["section_check"] = check;
  // A case that decides the statistic and reads more over the whole deck raises the verdict's value.
  for (const auto& e : check["cases"])
    if (e.value("decisive", false) && e.contains("refined_value") && e.contains("value") &&
        e["refined_value"].get<double>() > v->value && !(e["refined_value"].get<double>() > v->limit))
      take_larger(*v, e["refined_value"].get<double>(), v->value, "rerun over every deck node");
  s.json["verdicts"] = eurocode::to_json(s.verdicts);
  if (check.value("resolved", false)) return;
  const nlohmann::json* worst = nullptr;  // the unresolved case read highest (one without a result first)
  for (const auto& e : check["cases"])
    if (!e.value("resolved", false) &&
        (!worst || !e.contains("refined_value") ||
         (worst->contains("refined_value") && e["refined_value"].get<double>() > (*worst)["refined_value"].get<double>())))
      worst = &e;
  std::string what = "the rerun over the deck gave no result (" + check.value("message", "") + ")";
  if (worst && worst->contains("refined_value")) {
    const double refined = (*worst)["refined_value"].get<double>();
    const std::string at = worst->contains("x_m") ? " at x = " + format_number((*worst)["x_m"].get<double>(), 4) + " m" : "";
    what = "its case " + worst->value("case", "") + " reads " + format_number(refined, 4) + " m/s^2" + at + " against " +
           format_number((*worst)["value"].get<double>(), 4) + " at the sections";
    if (refined > v->limit && worst->value("decisive", false)) {
      v->status = eurocode::CheckStatus::fail;
      v->value = refined;
      v->utilisation = refined / v->limit;
      if (v->governing && worst->contains("x_m")) v->governing->x_m = (*worst)["x_m"].get<double>();
      v->note += "; the value is the rerun's over every deck node (summary.json section_check): " + what;
    }
  } else if (worst) {
    what = "its case " + worst->value("case", "") + " gave no result over the deck (" + worst->value("status", "") + ": " +
           worst->value("message", "") + ")";
  }
  if (v->status == eurocode::CheckStatus::pass) {
    v->status = eurocode::CheckStatus::unresolved;
    v->note += "; rerun with sections at every deck node, " + what + " (summary.json section_check)";
  }
  s.json["warnings"].push_back({{"scope", "sections/deck_acceleration"},
                                {"message", "outputs.sections_m does not cover the deck's largest acceleration: " + what +
                                                "; add sections there (EN 1990 A2.4.4.2.1: the peak over the deck)"}});
  s.record_outcome();
}

// HSLM-A is the set of ten (EN 1991-2 Table 6.4, 6.4.6.1.1): a campaign that runs some of them has not
// made the HSLM check (Annex E's choice of one critical train is not implemented): its passing deck
// acceleration is incomplete — after the reruns, which still say what the trains run give. HSLM-A1 alone
// passed a 20 m / 4.3 Hz span at 2.46 m/s² that HSLM-A3 fails at 7.56 (sixth review).
// A passing deck acceleration that is not the EN 1991-2 HSLM check becomes incomplete, with the reason.
static void not_the_hslm_check(Summary& s, const std::string& note, const std::string& warning) {
  for (eurocode::Verdict& v : s.verdicts)
    if (v.id == "deck_acceleration" && v.status == eurocode::CheckStatus::pass) {
      v.status = eurocode::CheckStatus::incomplete;
      v.note += "; " + note;
      s.json["warnings"].push_back({{"scope", "trains"}, {"message", warning}});
      s.record_outcome();
    }
}

static void add_hslm_set_check(Summary& s, const Campaign& c) {
  const std::string missing = missing_hslm_a(c);
  if (!missing.empty())
    not_the_hslm_check(
        s,
        "HSLM-A without " + missing +
            ": EN 1991-2 Table 6.4 asks for every one of HSLM-A1 to A10 (Annex E's critical train is not implemented)",
        "HSLM-A without " + missing +
            ": the deck acceleration is not the EN 1991-2 HSLM check (Table 6.4: HSLM-A1 to A10) and cannot pass");
  // EN 1991-2 6.4.6.1.1 Table 6.4: a simply supported span shorter than 7 m is checked with HSLM-B
  // (Fig. 6.13), which the library does not hold (a 5 m span passed HSLM-A at 2.36 m/s² where an HSLM-B
  // of 20 forces at 2.5 m reads 6.63: seventh review).
  if (short_span_under_hslm_a(c))
    not_the_hslm_check(s,
                       "a simple span of " + format_number(c.bridge.spans_m[0]) +
                           " m < 7 m: EN 1991-2 Table 6.4 asks for HSLM-B (Fig. 6.13), not HSLM-A, and HSLM-B is not in the "
                           "train library",
                       "a simple span under 7 m: EN 1991-2 Table 6.4 checks it with HSLM-B (Fig. 6.13), not HSLM-A; the "
                       "deck acceleration cannot pass on HSLM-A");
}

// Damping above EN 1991-2 Table 6.6 (+ Δζ of Eq. 6.13 for moving forces and modal groups) for the deck's
// type and longest span needs its source (bridge.damping_source: a measurement, the authority's value), as a
// limits override does: without one a passing deck acceleration is incomplete (ζ 3 % on a 40 m prestressed
// span passed at 1.99 m/s² where Table 6.6's 1 % fails at 4.21: issue 38). Nominal groups and bounds only:
// an uncertain run's ζ is a sample of the distribution the campaign states.
static void add_damping_source_check(Summary& s, const Campaign& c) {
  nlohmann::json groups = nlohmann::json::array();
  const std::string above = damping_above_table_6_6(c, &groups);
  const std::string type = c.bridge_type ? std::string(eurocode::to_string(*c.bridge_type))
                                         : "bridge_type not given: the row that allows the most, filler beam / RC";
  s.json["damping_rule"] = {{"bridge_type", type},
                            {"groups", groups},
                            {"source", c.damping_source},
                            {"clause", "EN 1991-2 6.4.6.3.1, Table 6.6 + Eq. (6.13) (Δζ for moving forces only)"}};
  if (above.empty()) return;
  if (!c.damping_source.empty()) {
    for (eurocode::Verdict& v : s.verdicts)
      if (v.id == "deck_acceleration")
        v.note += (v.note.empty() ? "" : "; ") + std::string("damping above EN 1991-2 Table 6.6 + Δζ (") + above +
                  ") from bridge.damping_source: " + c.damping_source;
    s.record_outcome();
    return;
  }
  const std::string why = "damping above EN 1991-2 Table 6.6 + Δζ for the deck (" + type + ", longest span " +
                          format_number(*std::max_element(c.bridge.spans_m.begin(), c.bridge.spans_m.end())) + " m): " + above +
                          ", without bridge.damping_source";
  for (eurocode::Verdict& v : s.verdicts)
    if (v.id == "deck_acceleration" && v.status == eurocode::CheckStatus::pass) {
      v.status = eurocode::CheckStatus::incomplete;
      v.note += (v.note.empty() ? "" : "; ") + why;
    }
  s.json["warnings"].push_back({{"scope", "damping"},
                                {"message", "/bridge/damping_ratio: " + why +
                                                ": give the damping's source (a measurement, the authority's value) in "
                                                "bridge.damping_source, or use at most the Table 6.6 value (6.4.6.3.1)"}});
  s.record_outcome();
}

static void add_speed_refinement(Summary& s, const Prepared& p, const std::vector<Case>& cases,
                                 const std::vector<CaseResult>& results, int n_threads) {
  std::vector<RefinedCheck> checks;
  for (const eurocode::Verdict& v : s.verdicts)
    if ((v.id == "deck_acceleration" || v.id == "passenger_comfort") && v.status == eurocode::CheckStatus::pass)
      checks.push_back({v.id, v.limit, v.value});
  if (checks.empty()) return;
  const nlohmann::json check = speed_refinement_check(p, cases, results, checks, n_threads);
  s.json["speed_refinement"] = check;
  if (!check.is_object()) return;
  // A peak the search found above the verdict's value raises it, where that peak is the statistic's own (a
  // smooth rail, or the "max" statistic): refined_above_limit's rule.
  for (eurocode::Verdict& v : s.verdicts) {
    if (v.status != eurocode::CheckStatus::pass) continue;
    for (const auto& pt : check["points"]) {
      if (pt.value("check", "") != v.id || !pt.contains("refined_value") || pt["refined_value"].get<double>() > v.limit) continue;
      const std::string band = pt.value("band", "");
      const bool smooth = band == "smooth" ||
                          std::any_of(p.campaign->irregularities.band_sets.begin(), p.campaign->irregularities.band_sets.end(),
                                      [&](const auto& b) { return b.name == band && b.smooth; });
      if (smooth || p.campaign->checks.statistic.kind == Statistic::Kind::max)
        take_larger(v, pt["refined_value"].get<double>(), v.value,
                    "speed refinement's peak at " + label(pt["refined_speed_kmh"].get<double>()) + " km/h");
    }
  }
  s.json["verdicts"] = eurocode::to_json(s.verdicts);
  if (check.value("resolved", true)) return;
  for (eurocode::Verdict& v : s.verdicts) {
    // The unresolved peak found highest (one without a result first) names the place to refine.
    const nlohmann::json* worst = nullptr;
    for (const auto& pt : check["points"])
      if (pt.value("check", "") == v.id && !pt.value("resolved", false) &&
          (!worst || pt.value("refined_value", INFINITY) > worst->value("refined_value", INFINITY)))
        worst = &pt;
    if (!worst || v.status != eurocode::CheckStatus::pass) continue;
    const nlohmann::json& w = *worst;
    const std::string where = w.value("group", "") + "/" + w.value("train", "") + "/" + w.value("band", "");
    const std::string where_found = w.contains("resonance")
                                        ? " (near the resonance n0·λ/" + std::to_string(w["resonance"].value("order", 0)) +
                                              " = " + format_number(w["resonance"].value("frequency_hz", 0.0), 4) + " Hz × " +
                                              format_number(w["resonance"].value("wavelength_m", 0.0), 4) + " m/" +
                                              std::to_string(w["resonance"].value("order", 0)) + " = " +
                                              label(w["speed_kmh"].get<double>()) + " km/h, not among the speeds analysed)"
                                        : " (between the speeds analysed next to " + label(w["speed_kmh"].get<double>()) +
                                              " km/h, which read " + format_number(w["value"].get<double>(), 4) + " m/s^2)";
    const std::string what =
        w.contains("refined_value")
            ? format_number(w["refined_value"].get<double>(), 4) + " m/s^2 at " + label(w["refined_speed_kmh"].get<double>()) +
                  " km/h" + where_found + ", against the verdict's " + format_number(v.value, 4) + " m/s^2 and the limit " +
                  format_number(v.limit, 4)
            : "no result at " + label(w["refined_speed_kmh"].get<double>()) + " km/h (" + w.value("status", "") + ")";
    v.status = eurocode::CheckStatus::unresolved;
    v.note = (v.note.empty() ? "" : v.note + "; ") + "the speeds analysed do not resolve a resonance peak: " + where + " gives " +
             what + " (summary.json speed_refinement)";
    refined_above_limit(v, w, *p.campaign);
    s.json["warnings"].push_back(
        {{"scope", "speed_refinement/" + v.id},
         {"message", where + ": the " + (v.id == "deck_acceleration" ? "deck" : "passenger car-body") +
                         " acceleration between the speeds analysed reaches " + what +
                         ": the speeds are too coarse near this resonance; analyse smaller increments there (EN 1991-2 "
                         "6.4.6.2, e.g. {\"eurocode\": {...}} speeds refined around every resonance)"}});
  }
  s.record_outcome();
}

// A whole run's exports: cases.csv, metrics.csv, campaign.json, the summary with its verdicts (the
// governing cases rerun with histories, their convergence check), provenance, the optional JUnit file.
static int write_whole_run_exports(const PipelineRun& run, const RunOptions& opt) {
  const Campaign& campaign = run.campaign;
  const std::vector<Case>& cases = run.cases;
  Store& store = run.store;
  const Prepared* prepared = &run.prepared;
  const int n_threads = run.n_threads;
  const double wall = run.wall_s;
  const std::size_t n_run = run.n_run;
  {
    // The rows of this expansion only: an adaptive study's folder also holds the later stages' runs
    // (their indices lie beyond an earlier stage's cases), which the next stage resumes.
    std::vector<CaseResult> results = store.load();
    std::erase_if(results, [&](const CaseResult& r) {
      return r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size() ||
             cases[static_cast<std::size_t>(r.index)].key != r.key;
    });
    const std::filesystem::path dir(opt.output_dir);
    write_file_atomically(dir / "cases.csv", cases_csv(campaign, cases, prepared->columns, results));
    write_file_atomically(dir / "metrics.csv", metrics_csv(campaign, cases, results));
    write_file_atomically(dir / "campaign.json", campaign.normalised.dump(1) + "\n");
    Summary summary = summarise(*prepared, cases, results);
    // A stop asked for after the last case (issue 38: Slurm's SIGTERM) starts no post-run work — the
    // governing reruns, the convergence and section checks cost several cases each: interrupted, as a
    // run stopped among its cases is; --resume finds every case stored and does them then.
    if (summary.complete && stop_requested().load()) {
      std::fprintf(stderr,
                   "viaduct run: stopped with all %zu cases finished (kept in %s/results.sqlite), before the checks "
                   "that rerun the governing cases; continue with --resume\n",
                   results.size(), opt.output_dir.c_str());
      return 3;
    }
    if (summary.complete) {
      // The verdicts' governing cases rerun with their histories, kept for the report whatever
      // keep_histories says, and compared with their refined reruns (issue 19).
      const std::map<std::string, CaseResult> governing = rerun_governing_cases(*prepared, cases, summary.json);
      for (const auto& [key, r] : governing)
        if (r.status == "ok" && !r.history_csv.empty()) store.insert_history(key, r.history_csv);
      if (campaign.convergence) add_convergence(summary, convergence_check(*prepared, cases, summary.json, governing));
      add_damping_check(summary, *prepared, cases, results);
      add_section_check(summary, *prepared, cases, results);
      if (campaign.speed_refinement) {
        add_speed_refinement(summary, *prepared, cases, results, n_threads);
      } else {
        summary.json["warnings"].push_back({{"scope", "speed_refinement"},
                                            {"message",
                                             "\"speed_refinement\": false: the peaks between the speeds analysed "
                                             "were not searched (EN 1991-2 6.4.6.2: smaller increments near "
                                             "resonant speeds)"}});
      }
      add_hslm_set_check(summary, campaign);
      add_damping_source_check(summary, campaign);
    }
    // What produced these results (issue 19). The one block of summary.json that differs between runs of
    // the same campaign (date, host, threads, ranks): byte comparisons of results leave it out.
    summary.json["provenance"] = run_provenance_of(campaign, summary, n_threads, opt);
    store.record_export(summary.json["provenance"],
                        summary.json.contains("verdicts") ? summary.json["verdicts"] : nlohmann::json(),
                        summary.json.contains("uncertainty") ? summary.json["uncertainty"] : nlohmann::json());
    write_file_atomically(dir / "summary.json", summary.json.dump(1) + "\n");
    if (!opt.junit_path.empty()) write_file_atomically(opt.junit_path, junit_xml(campaign, summary.verdicts));

    if (!summary.complete) {
      std::fprintf(stderr,
                   "viaduct run: stopped with %zu of %zu cases finished (kept in %s/results.sqlite); "
                   "continue with --resume\n",
                   results.size(), cases.size(), opt.output_dir.c_str());
      return 3;
    }
    if (!opt.quiet) {
      std::printf("viaduct run: %s: %zu cases, %.1f s on %d thread%s (%.1f cases/min this run), hash %s\n",
                  printable(campaign.name).c_str(), cases.size(), wall, n_threads, n_threads == 1 ? "" : "s",
                  wall > 0 ? n_run / wall * 60.0 : 0.0, campaign.hash.c_str());
      for (const auto& v : summary.verdicts) {
        const std::string status = eurocode::to_string(v.status);
        // Ids, trains, variants and notes carry the campaign's names: printable (issue 38).
        const std::string id = printable(v.id);
        // One spelling for the reader (input/units.hpp), padded to 6 columns (not bytes: "²" is two).
        std::string unit = unit_text(v.unit);
        std::size_t cols = 0;
        for (const char ch : unit) cols += (static_cast<unsigned char>(ch) & 0xC0) != 0x80;
        unit.append(cols < 6 ? 6 - cols : 0, ' ');
        if (status == "not_checkable_in_planar_model") {  // no value and no limit to show
          std::printf("  %-44s %-30s %s\n", id.c_str(), status.c_str(), unit.c_str());
          continue;
        }
        // Static load models (LM71) have no speed.
        std::string governing;
        if (v.governing)
          governing = v.governing->speed_m_per_s > 0
                          ? v.governing->train + " @ " + label(eurocode::speed_kmh(v.governing->speed_m_per_s)) + " km/h"
                          : v.governing->train + " (static)";
        if (v.governing && !v.governing->variant.empty()) governing += " [" + v.governing->variant + "]";
        if (v.governing && v.governing->contact_loss_cases > 0)
          governing += " CONTACT LOSS in " + std::to_string(v.governing->contact_loss_cases);
        // The limit only where one applies (never "limit 0"); a check not made prints its reason (the note).
        char lim[32] = "-", value[32] = "-";
        if (v.limit > 0) std::snprintf(lim, sizeof lim, "%.4g", v.limit);
        if (v.has_value) std::snprintf(value, sizeof value, "%.4g", v.value);
        const bool made = v.has_value && v.status != eurocode::CheckStatus::not_checked;
        std::printf("  %-44s %-30s %10s %s limit %8s  %s\n", id.c_str(), status.c_str(), value, unit.c_str(), lim,
                    printable(made ? governing : units_in_text(v.note)).c_str());
      }
      print_uncertainty(summary.json);
      print_outcome(summary.json);
      std::printf("  outputs in %s/ (results.sqlite, cases.csv, summary.json, campaign.json)\n", opt.output_dir.c_str());
    }
    if (summary.n_failed > 0) {
      std::fprintf(stderr, "viaduct run: %d case(s) failed (status and message in results.sqlite and cases.csv)\n",
                   summary.n_failed);
      return 3;
    }
    return summary.passed() ? 0 : 1;
  }
}

// "uncertain": {"adaptive": …} (campaigns/uncertain.hpp): stages of initial, 2·initial … samples, each a
// whole run of the campaign with that N into the same folder (the next resumes the last: a Sobol'
// design's first N runs are any longer design's), until the summary says the target is reached or
// max_samples ran. Anything the parser refuses is refused by the first stage.
static int run_adaptive(nlohmann::json stage, const RunOptions& opt, const PipelineSteps& steps) {
  nlohmann::json& u = stage["uncertain"];
  nlohmann::json& a = u["adaptive"];
  const bool readable = a.is_object() && u.contains("samples") && u["samples"].is_number_integer() &&
                        (!a.contains("max_samples") || a["max_samples"].is_number_integer()) &&
                        (!a.contains("initial_samples") || a["initial_samples"].is_number_integer());
  if (!readable) return run_pipeline(stage, opt, steps);  // the parser names what is wrong
  const long max_n = a.contains("max_samples") ? a["max_samples"].get<long>() : u["samples"].get<long>();
  long n = a.contains("initial_samples") ? a["initial_samples"].get<long>() : std::min(16L, max_n);
  a["max_samples"] = max_n;
  a["initial_samples"] = n;
  RunOptions o = opt;
  // SIGINT/SIGTERM at any point of the study, also between two stages (Slurm's time limit used to be
  // lost there): the stage in hand stops as a single run does, and no further stage starts.
  const StopOnSignals stop_on_signals;
  for (;;) {
    u["samples"] = std::min(n, max_n);
    const int status = run_pipeline(stage, o, steps);
    if (status >= 2) return status;
    if (stop_requested().load()) {
      std::fprintf(stderr,
                   "viaduct run: adaptive sampling: stopped after the stage of %ld samples (kept in %s/results.sqlite); "
                   "continue with --resume\n",
                   std::min(n, max_n), opt.output_dir.c_str());
      return 3;
    }
    nlohmann::json s;
    try {
      s = read_json_file((std::filesystem::path(opt.output_dir) / "summary.json").string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "viaduct run: adaptive sampling: cannot read the stage's summary.json: %s\n",
                   printable(e.what()).c_str());
      return 3;
    }
    const nlohmann::json& ad = s["uncertainty"]["adaptive"];
    if (!ad.is_object() || ad.value("reached", false) || n >= max_n) return status;
    if (!opt.quiet)
      std::printf("viaduct run: adaptive sampling: %ld samples give a half width of %.4g > %.4g; continuing with %ld\n",
                  std::min(n, max_n), ad["stages"].back().value("half_width", 0.0), ad.value("half_width", 0.0),
                  std::min(2 * n, max_n));
    n *= 2;
    o.resume = true;
  }
}

int run_campaign_cli(const nlohmann::json& root, const RunOptions& opt) {
  PipelineSteps steps;
  steps.exports = [&opt](const PipelineRun& run) { return write_whole_run_exports(run, opt); };
  if (root.is_object() && root.contains("uncertain") && root["uncertain"].is_object() && root["uncertain"].contains("adaptive"))
    return run_adaptive(root, opt, steps);
  return run_pipeline(root, opt, steps);
}

}  // namespace viaduct::campaigns
