#include "engine/passage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "engine/divergence.hpp"
#include "engine/newmark.hpp"
#include "engine/section_recorder.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/json_input.hpp"

namespace viaduct {
double passage_duration_s(const StructureModel& model, const std::vector<Axle>& axles, double speed_m_per_s) {
  double last = 0.0;
  for (const Axle& a : axles) last = std::max(last, a.offset_m);
  const BeamMesh& beam = model.running_beam();
  return (beam.x_end() - beam.x_begin() + last) / speed_m_per_s;
}

void add_axle_loads(const StructureModel& model, const std::vector<Axle>& axles, double x_lead, Eigen::VectorXd& f) {
  const BeamMesh& beam = model.running_beam();
  for (const Axle& a : axles) {
    const double x = x_lead - a.offset_m;
    if (x < beam.x_begin() || x > beam.x_end()) continue;
    const DofCombination n = beam_field_at(beam, x, BeamField::displacement);
    for (int i = 0; i < 4; ++i)
      if (n.dof[i] >= 0) f[n.dof[i]] -= a.load_N * n.weight[i];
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
    sections_.push_back({beam_field_at(bridge, std::clamp(x, 0.0, L), BeamField::displacement), x});
  }
  for (size_t k = 0; k < in.rail_sections_m.size(); ++k) {
    const double x = in.rail_sections_m[k];
    if (!model.has_track())
      throw std::invalid_argument("outputs.rail_sections_m: the model has no track (\"track\": null)");
    const BeamMesh& r = model.rail_beam();
    if (x < r.x_begin() - tol || x > r.x_end() + tol)
      throw std::invalid_argument("outputs.rail_sections_m[" + std::to_string(k) + "] = " + format_number(x) +
                                  ": expected a rail point within [" + format_number(r.x_begin()) + ", " + format_number(r.x_end()) +
                                  "] m");
    rail_.push_back({beam_field_at(r, x, BeamField::displacement), x});
  }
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
}

void SectionRecorder::record(const NewmarkStateView& state, std::vector<double>* row) {
  const auto u = state.displacement();
  const auto v = state.velocity();
  const auto a = state.acceleration();
  for (size_t k = 0; k < sections_.size(); ++k) {
    const double w = sections_[k].w.evaluate(u), vel = sections_[k].w.evaluate(v), acc = sections_[k].w.evaluate(a);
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
}

void SectionRecorder::write_extremes(PassageResult& r) const {
  r.sections = section_extremes_;
  r.rail_sections = rail_extremes_;
}

PassageResult run_moving_force_passage(const StructureModel& model, const PassageInput& in, bool keep_history) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (!(in.speed_m_per_s > 0)) throw std::invalid_argument("speed must be > 0");
  if (in.axles.empty()) throw std::invalid_argument("axles: at least one axle is needed");
  SectionRecorder recorder(model, in.outputs);
  const int every = std::max(1, in.outputs.history_every);

  PassageResult res;
  res.dofs = model.n_dofs();
  res.dt_s = in.solver.dt_s;
  res.speed_m_per_s = in.speed_m_per_s;
  res.rayleigh = model.rayleigh();
  res.solver = in.solver;
  const double crossing = passage_duration_s(model, in.axles, in.speed_m_per_s);
  res.duration_s = crossing + in.solver.free_vibration_s;
  {
    // Bounded before the cast (a step count beyond int returned all-zero peaks, issue 18).
    const double steps = std::ceil(res.duration_s / in.solver.dt_s - 1e-9);
    if (!(steps >= 1 && steps <= 2.0e8))
      throw std::invalid_argument("passage of " + std::to_string(res.duration_s) + " s at dt = " + std::to_string(in.solver.dt_s) +
                                  " s: " + std::to_string(steps) + " steps, expected 1 to 2e8");
    res.steps = static_cast<int>(steps);
  }

  NewmarkIntegrator integ(model.mass(), model.damping(), model.stiffness(),
                          {in.solver.dt_s, in.solver.newmark_beta, in.solver.newmark_gamma, in.solver.alpha_m()});
  const int n = model.n_dofs();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  const double x0 = model.running_beam().x_begin();
  add_axle_loads(model, in.axles, x0, f);
  integ.initialise(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), f);

  if (keep_history) {
    res.history.columns.push_back("t_s");
    recorder.add_columns(res.history.columns);
  }
  auto record = [&](int step) {
    std::vector<double>* row = (keep_history && step % every == 0) ? &res.history.values : nullptr;
    if (row) row->push_back(integ.time());
    recorder.record(integ.state(), row);
  };

  record(0);
  for (int step = 1; step <= res.steps; ++step) {
    f.setZero();
    add_axle_loads(model, in.axles, x0 + in.speed_m_per_s * step * in.solver.dt_s, f);
    integ.step(f);
    if (!(integ.max_abs_displacement() <= divergence_displacement_m))  // also catches NaN
      throw DivergenceError("moving-force passage diverged (non-finite or unbounded displacement) at t = " +
                                std::to_string(integ.time()) + " s, step " + std::to_string(step),
                            integ.time());
    record(step);
  }
  recorder.write_extremes(res);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

}  // namespace viaduct
