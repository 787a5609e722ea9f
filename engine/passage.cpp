#include "engine/passage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "engine/divergence.hpp"
#include "engine/newmark.hpp"
#include "engine/passage_block.hpp"
#include "engine/section_recorder.hpp"
#include "engine/sparse_ldlt.hpp"
#include "input/json_input.hpp"

namespace viaduct {
double passage_duration_s(const StructureModel& model, const std::vector<Axle>& axles, double speed_m_per_s) {
  double last = 0.0;
  for (const Axle& a : axles) last = std::max(last, a.offset_m);
  const BeamMesh& beam = model.running_beam();
  return (beam.x_end() - beam.x_begin() + last) / speed_m_per_s;
}

void add_axle_loads(const StructureModel& model, const std::vector<Axle>& axles, double x_lead, Eigen::VectorXd& f) {
  add_axle_loads(model, axles, x_lead, f.data(), 1);
}

void add_axle_loads(const StructureModel& model, const std::vector<Axle>& axles, double x_lead, double* f, int stride) {
  const BeamMesh& beam = model.running_beam();
  for (const Axle& a : axles) {
    const double x = x_lead - a.offset_m;
    if (x < beam.x_begin() || x > beam.x_end()) continue;
    const DofCombination n = beam_field_at(beam, x, BeamField::displacement);
    for (int i = 0; i < 4; ++i)
      if (n.dof[i] >= 0) f[static_cast<std::ptrdiff_t>(n.dof[i]) * stride] -= a.load_N * n.weight[i];
    if (!beam.has_twist()) continue;
    // A deck with torsion (issue 40): the load on the loaded track's line at e also twists it, torque P·e.
    const TwistCombination t = twist_at(beam, x, beam.eccentricity_m);
    for (int i = 0; i < 2; ++i)
      if (t.dof[i] >= 0) f[static_cast<std::ptrdiff_t>(t.dof[i]) * stride] -= a.load_N * t.weight[i];
  }
}

Eigen::VectorXd static_displacement(const StructureModel& model, const Eigen::VectorXd& f) {
  LdltFactor chol(model.stiffness(), FillOrdering::amd, "static_displacement: K");
  Eigen::VectorXd u(f.size());
  chol.solve(f, u);
  return u;
}

SectionRecorder::SectionRecorder(const StructureModel& model, const OutputRequest& in) : model_(model) {
  const BeamMesh& bridge = model.bridge_beam();
  const double L = bridge.x_end();
  const double tol = 1e-9 * std::max(1.0, L);
  for (size_t k = 0; k < in.sections_m.size(); ++k) {
    const double x = in.sections_m[k];
    if (x < -tol || x > L + tol)
      throw std::invalid_argument("outputs.sections_m[" + std::to_string(k) + "] = " + format_number(x) +
                                  ": expected a bridge section within [0, " + format_number(L) + "] m");
    if (model.n_decks() > 1 && model.deck_at(std::clamp(x, 0.0, L)) < 0)
      throw std::invalid_argument("outputs.sections_m[" + std::to_string(k) + "] = " + format_number(x) +
                                  ": expected a section on a deck, not in a joint gap between two decks");
    sections_.push_back({beam_field_at(bridge, std::clamp(x, 0.0, L), BeamField::displacement), x});
    // A deck with torsion (issue 40): the section is read under the loaded track, w + e·φ.
    if (bridge.has_twist()) twist_.push_back(twist_at(bridge, std::clamp(x, 0.0, L), bridge.eccentricity_m));
    if (bridge.has_twist()) phi_.push_back(twist_at(bridge, std::clamp(x, 0.0, L), 1.0));
  }
  for (size_t k = 0; k < in.rail_sections_m.size(); ++k) {
    const double x = in.rail_sections_m[k];
    if (!model.has_track()) throw std::invalid_argument("outputs.rail_sections_m: the model has no track (\"track\": null)");
    const BeamMesh& r = model.rail_beam();
    if (x < r.x_begin() - tol || x > r.x_end() + tol)
      throw std::invalid_argument("outputs.rail_sections_m[" + std::to_string(k) + "] = " + format_number(x) +
                                  ": expected a rail point within [" + format_number(r.x_begin()) + ", " +
                                  format_number(r.x_end()) + "] m");
    rail_.push_back({beam_field_at(r, x, BeamField::displacement), x});
  }
  if (in.shear)
    for (const Probe& p : sections_) {
      shear_left_.push_back(model.shear_probe(std::clamp(p.x_m, 0.0, L), true));
      shear_right_.push_back(model.shear_probe(std::clamp(p.x_m, 0.0, L), false));
    }
  if (in.reactions)
    for (int k = 0; k < static_cast<int>(model.supports().size()); ++k) {
      reaction_.push_back(model.reaction_probe(k));
      support_extremes_.push_back({model.supports()[static_cast<std::size_t>(k)].x_m, 0.0, 0.0});
    }
  if (bridge.has_twist()) {
    constexpr double base_m = 3.0;  // EN 1990 A2.4.4.2.2(2): the twist over a length of 3 m
    std::vector<double> starts;
    for (double x : bridge.node_x)
      for (double a : {x, x - base_m})
        if (a >= -tol && a + base_m <= L + tol &&
            (model.n_decks() < 2 ||
             (model.deck_at(std::max(a, 0.0)) >= 0 && model.deck_at(std::max(a, 0.0)) == model.deck_at(std::min(a + base_m, L)))))
          starts.push_back(std::clamp(a, 0.0, L - base_m));
    std::sort(starts.begin(), starts.end());
    starts.erase(std::unique(starts.begin(), starts.end(), [&](double a, double b) { return std::abs(a - b) <= tol; }),
                 starts.end());
    for (double a : starts) twist_windows_.push_back({twist_at(bridge, a, 1.0), twist_at(bridge, a + base_m, 1.0), a});
  }
  reads_loads_ = !model.has_track() && (in.shear || in.reactions);
  force_histories_ = in.force_histories;
  section_extremes_.resize(sections_.size());
  rail_extremes_.resize(rail_.size());
  for (size_t k = 0; k < sections_.size(); ++k) section_extremes_[k].x_m = sections_[k].x_m;
  for (size_t k = 0; k < rail_.size(); ++k) rail_extremes_[k].x_m = rail_[k].x_m;
}

void SectionRecorder::add_columns(std::vector<std::string>& c) const {
  for (const auto& s : sections_) {
    const std::string x = format_number(s.x_m);
    c.push_back("w_m@x=" + x);
    c.push_back("v_ms@x=" + x);
    c.push_back("a_ms2@x=" + x);
    c.push_back("M_Nm@x=" + x);
  }
  for (const auto& s : rail_) c.push_back("rail_w_m@x=" + format_number(s.x_m));
  for (const auto& s : sections_)
    if (!phi_.empty()) c.push_back("twist_a_rad_s2@x=" + format_number(s.x_m));  // a deck with torsion (issue 40)
  if (!force_histories_) return;
  for (size_t k = 0; k < shear_left_.size(); ++k) {
    c.push_back("V_left_N@x=" + format_number(sections_[k].x_m));
    c.push_back("V_right_N@x=" + format_number(sections_[k].x_m));
  }
  for (size_t k = 0; k < reaction_.size(); ++k) c.push_back("R_N@support=" + std::to_string(k));
}

void SectionRecorder::record(const NewmarkStateView& state, std::vector<double>* row) {
  const auto u = state.displacement();
  const auto v = state.velocity();
  const auto a = state.acceleration();
  for (size_t k = 0; k < sections_.size(); ++k) {
    double w = sections_[k].w.evaluate(u), vel = sections_[k].w.evaluate(v), acc = sections_[k].w.evaluate(a);
    if (!twist_.empty()) w += twist_[k].evaluate(u), vel += twist_[k].evaluate(v), acc += twist_[k].evaluate(a);
    const double m = model_.bridge_moment(state.u, state.stride, sections_[k].x_m);
    SectionExtremes& e = section_extremes_[k];
    e.max_abs_displacement_m = std::max(e.max_abs_displacement_m, std::abs(w));
    e.min_displacement_m = std::min(e.min_displacement_m, w);
    e.max_abs_velocity_ms = std::max(e.max_abs_velocity_ms, std::abs(vel));
    e.max_abs_acceleration_ms2 = std::max(e.max_abs_acceleration_ms2, std::abs(acc));
    e.max_abs_bending_moment_Nm = std::max(e.max_abs_bending_moment_Nm, std::abs(m));
    e.max_bending_moment_Nm = std::max(e.max_bending_moment_Nm, m);
    e.min_bending_moment_Nm = std::min(e.min_bending_moment_Nm, m);
    if (row) row->insert(row->end(), {w, vel, acc, m});
  }
  for (size_t k = 0; k < rail_.size(); ++k) {
    const double w = rail_[k].w.evaluate(u);
    SectionExtremes& e = rail_extremes_[k];
    e.max_abs_displacement_m = std::max(e.max_abs_displacement_m, std::abs(w));
    e.min_displacement_m = std::min(e.min_displacement_m, w);
    if (row) row->push_back(w);
  }
  if (row)
    for (const TwistCombination& t : phi_) row->push_back(t.evaluate(a));
  for (const TwistWindow& w : twist_windows_) {
    const double d = std::abs(w.end.evaluate(u) - w.begin.evaluate(u));
    if (d > max_twist_3m_rad_) max_twist_3m_rad_ = d, max_twist_3m_x_m_ = w.x_m;
  }
  if (!shear_left_.empty() || !reaction_.empty()) record_forces(state, force_histories_ ? row : nullptr);
}

// The shear and reactions of the state (issue 39 item 3): each probe's terms, and the loads on a bare deck.
void SectionRecorder::record_forces(const NewmarkStateView& state, std::vector<double>* row) {
  const auto u = state.displacement();
  const auto v = state.velocity();
  const auto a = state.acceleration();
  auto force = [&](const DeckForceProbe& p) { return p.empty() ? 0.0 : p.evaluate(u, v, a) + load_share(p, loads_); };
  for (size_t k = 0; k < shear_left_.size(); ++k) {
    const double left = force(shear_left_[k]), right = force(shear_right_[k]);
    SectionExtremes& e = section_extremes_[k];
    e.max_abs_shear_left_N = std::max(e.max_abs_shear_left_N, std::abs(left));
    e.max_abs_shear_right_N = std::max(e.max_abs_shear_right_N, std::abs(right));
    e.max_abs_shear_N = std::max(e.max_abs_shear_left_N, e.max_abs_shear_right_N);
    if (row) row->insert(row->end(), {left, right});
  }
  for (size_t k = 0; k < reaction_.size(); ++k) {
    const double r = force(reaction_[k]);
    if (row) row->push_back(r);
    SupportExtremes& e = support_extremes_[k];
    e.max_reaction_N = std::max(e.max_reaction_N, r);
    e.min_reaction_N = std::min(e.min_reaction_N, r);
  }
}

void SectionRecorder::write_extremes(PassageResult& r) const {
  r.sections = section_extremes_;
  r.supports = support_extremes_;
  r.shear = !shear_left_.empty();
  r.rail_sections = rail_extremes_;
  r.max_twist_3m_rad = max_twist_3m_rad_;
  r.max_twist_3m_x_m = max_twist_3m_x_m_;
}

namespace {

// One moving-force passage's own part of a block: its loads, its clock, its outputs.
struct MovingForceCase {
  const PassageInput& in;
  SectionRecorder recorder;
  PassageResult res;
  Eigen::VectorXd f;
  double t = 0.0;  // accumulated as NewmarkIntegrator::time() does
  int every = 1;
  bool active = true;
};

// The passage's fixed part (its step count bounded); the speed and axles are checked by the caller.
PassageResult passage_frame(const StructureModel& model, const PassageInput& in) {
  PassageResult res;
  res.dofs = model.n_dofs();
  res.dt_s = in.solver.dt_s;
  res.speed_m_per_s = in.speed_m_per_s;
  res.rayleigh = model.rayleigh();
  res.solver = in.solver;
  const double crossing = passage_duration_s(model, in.axles, in.speed_m_per_s);
  res.duration_s = crossing + in.solver.free_vibration_s;
  res.steps = detail::passage_steps(res.duration_s, in.solver.dt_s);
  return res;
}

// The block's cases must share the step matrix: the time step and the scheme (issue 20).
void check_block(const std::vector<PassageInput>& inputs) {
  const SolverSettings& st = inputs[0].solver;
  for (const PassageInput& in : inputs)
    if (in.solver.dt_s != st.dt_s || in.solver.newmark_beta != st.newmark_beta || in.solver.newmark_gamma != st.newmark_gamma ||
        in.solver.alpha_m() != st.alpha_m() || in.solver.alpha_f() != st.alpha_f())
      throw std::invalid_argument("moving-force block: its cases must share the time step and the Newmark scheme");
}

// One block's run: k cases, any trains and speeds, through one factor (AMD: fewest entries, the
// fastest full solve) with the state, loads and work vector n × k interleaved. A case that has ended or
// failed keeps a zero column.
class MovingForceBlock {
 public:
  MovingForceBlock(const StructureModel& model, const std::vector<PassageInput>& inputs, bool keep_history)
      : model_(model),
        keep_history_(keep_history),
        k_(static_cast<int>(inputs.size())),
        cases_(make_cases(model, inputs)),  // the inputs checked before the factorisation
        rc_(inputs[0].solver.scheme()),
        system_(model.mass(), model.damping(), model.stiffness(), rc_),
        cols_(model.n_dofs(), k_),
        Z_(cols_.nk, 0.0),
        worst_(static_cast<std::size_t>(k_), 0.0),
        F_prev_(rc_.alpha_f != 0.0 ? cols_.nk : 0, 0.0),
        F_alpha_(F_prev_.size(), 0.0),
        x0_(model.running_beam().x_begin()) {
    for (const auto& m : cases_) steps_ = std::max(steps_, m->res.steps);
  }

  // Each case at rest, its initial acceleration from M ü₀ = f₀ (NewmarkIntegrator::initialise).
  void start() {
    const int n = model_.n_dofs(), k = k_;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    std::optional<LdltFactor> mass;  // for the initial accelerations, once
    for (int c = 0; c < k; ++c) {
      MovingForceCase& m = *cases_[c];
      add_axle_loads(model_, m.in.axles, x0_, m.f);
      if (rc_.alpha_f != 0.0)
        for (int i = 0; i < n; ++i) F_prev_[static_cast<std::size_t>(i) * k + c] = m.f[i];
      const Eigen::VectorXd r = m.f - model_.damping() * zero - model_.stiffness() * zero;
      Eigen::VectorXd a0 = Eigen::VectorXd::Zero(n);
      if (r.squaredNorm() != 0.0) {
        if (!mass) mass.emplace(model_.mass(), FillOrdering::amd, "Newmark: mass matrix");
        mass->solve(r, a0);
      }
      const Eigen::VectorXd w1 = rc_.m0 * zero + rc_.m2 * zero + rc_.m3 * a0, w2 = rc_.c1 * zero + rc_.d4 * zero + rc_.d5 * a0;
      for (int i = 0; i < n; ++i) {
        cols_.W1[static_cast<std::size_t>(i) * k + c] = w1[i];
        cols_.W2[static_cast<std::size_t>(i) * k + c] = w2[i];
      }
      if (keep_history_) {
        m.res.history.columns.push_back("t_s");
        m.recorder.add_columns(m.res.history.columns);
      }
      record(m, c, 0);
    }
  }

  // The time loop: each case's loads into its column, one solve of the k columns, each case's guard
  // and records.
  void run(std::vector<MovingForceOutcome>& out) {
    for (int step = 1; step <= steps_; ++step) {
      std::fill(cols_.F.begin(), cols_.F.end(), 0.0);
      for (int c = 0; c < k_; ++c) {
        const MovingForceCase& m = *cases_[c];
        if (m.active)
          add_axle_loads(model_, m.in.axles, x0_ + m.in.speed_m_per_s * step * m.in.solver.dt_s, cols_.F.data() + c, k_);
      }
      system_.step(k_, rc_, alpha_point_loads(), cols_.U.data(), cols_.W1.data(), cols_.W2.data(), Z_.data(), worst_.data());
      for (int c = 0; c < k_; ++c) finish_step(*cases_[c], c, step, out[c]);
    }
  }

  void finish(double wall_s, std::vector<MovingForceOutcome>& out) {
    for (int c = 0; c < k_; ++c) {
      cases_[c]->recorder.write_extremes(cases_[c]->res);
      cases_[c]->res.wall_time_s = wall_s / k_;  // the block's time, shared
      out[c].result = std::move(cases_[c]->res);
    }
  }

 private:
  // The loads the step balances: f_{n+1} (α_f = 0), else f_{n+1−α_f} = (1 − α_f) f_{n+1} + α_f f_n
  // (engine/newmark_recurrence.hpp), f_n kept from the last step (at t = 0 the loads start() applied). A case
  // that has ended has a zero column in both.
  const double* alpha_point_loads() {
    if (rc_.alpha_f == 0.0) return cols_.F.data();
    const double af = rc_.alpha_f;
    for (std::size_t i = 0; i < cols_.F.size(); ++i) {
      const double next = cols_.F[i];
      F_alpha_[i] = (1 - af) * next + af * F_prev_[i];
      F_prev_[i] = next;
    }
    return F_alpha_.data();
  }
  static std::vector<std::unique_ptr<MovingForceCase>> make_cases(const StructureModel& model,
                                                                  const std::vector<PassageInput>& inputs) {
    std::vector<std::unique_ptr<MovingForceCase>> cases;
    for (const PassageInput& in : inputs) {
      if (!(in.speed_m_per_s > 0)) throw std::invalid_argument("speed must be > 0");
      if (in.axles.empty()) throw std::invalid_argument("axles: at least one axle is needed");
      SectionRecorder recorder(model, in.outputs);
      cases.push_back(std::make_unique<MovingForceCase>(MovingForceCase{in, std::move(recorder), passage_frame(model, in),
                                                                        Eigen::VectorXd::Zero(model.n_dofs()), 0.0,
                                                                        std::max(1, in.outputs.history_every), true}));
    }
    return cases;
  }
  void record(MovingForceCase& m, int c, int step) {
    std::vector<double>* row = (keep_history_ && step % m.every == 0) ? &m.res.history.values : nullptr;
    if (row) row->push_back(m.t);
    if (m.recorder.reads_deck_loads()) {  // the axles on the bare deck at this step (as run() loaded them)
      std::vector<LocatedLoad>& loads = m.recorder.deck_loads();
      loads.clear();
      const double x_lead = x0_ + m.in.speed_m_per_s * step * m.in.solver.dt_s;
      for (const Axle& ax : m.in.axles) {
        const LocatedLoad l = locate_load(model_.bridge_beam(), x_lead - ax.offset_m, ax.load_N);
        if (l.element >= 0) loads.push_back(l);
      }
    }
    m.recorder.record(cols_.column(c, &rc_), row);
  }
  void finish_step(MovingForceCase& m, int c, int step, MovingForceOutcome& out) {
    if (!m.active) return;
    m.t += m.in.solver.dt_s;
    try {
      if (!(worst_[c] <= divergence_displacement_m))  // also catches NaN
        throw DivergenceError("moving-force passage diverged (non-finite or unbounded displacement) at t = " +
                                  std::to_string(m.t) + " s, step " + std::to_string(step),
                              m.t);
      record(m, c, step);
    } catch (...) {
      out.error = std::current_exception();
      m.active = false;
    }
    if (step == m.res.steps) m.active = false;
    if (!m.active) {
      cols_.zero_column(c);
      for (std::size_t at = static_cast<std::size_t>(c); at < F_prev_.size(); at += static_cast<std::size_t>(k_))
        F_prev_[at] = 0.0;
    }
  }

  const StructureModel& model_;
  bool keep_history_;
  int k_;
  std::vector<std::unique_ptr<MovingForceCase>> cases_;
  NewmarkRecurrence rc_;
  NewmarkSystem system_;
  detail::BlockColumns cols_;
  kernels::BlockVector Z_;
  std::vector<double> worst_;
  kernels::BlockVector F_prev_, F_alpha_;  // α_f > 0: the last step's loads, and the α_f-point loads
  double x0_;
  int steps_ = 0;
};

}  // namespace

std::vector<MovingForceOutcome> run_moving_force_passages(const StructureModel& model, const std::vector<PassageInput>& inputs,
                                                          bool keep_history) {
  if (inputs.size() > static_cast<std::size_t>(LdltFactor::max_block))
    return detail::in_blocks<MovingForceOutcome>(
        inputs, [&](const std::vector<PassageInput>& part) { return run_moving_force_passages(model, part, keep_history); });
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<MovingForceOutcome> out(inputs.size());
  if (inputs.empty()) return out;
  check_block(inputs);
  MovingForceBlock block(model, inputs, keep_history);
  block.start();
  block.run(out);
  block.finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(), out);
  return out;
}

PassageResult run_moving_force_passage(const StructureModel& model, const PassageInput& in, bool keep_history) {
  std::vector<MovingForceOutcome> r = run_moving_force_passages(model, {in}, keep_history);
  if (r[0].error) std::rethrow_exception(r[0].error);
  return std::move(r[0].result);
}

}  // namespace viaduct
