// Moving-force passage over track + bridge (issue 2 benchmark): the seed's §3 bridge and track with a
// long approach so that the model has about 6 000 DOFs; ICE 2 axle loads at 300 km/h, dt = 0.5 ms.
#include <benchmark/benchmark.h>

#include <Eigen/CholmodSupport>
#include <ctime>
#include <fstream>

#include "model_file/model_json.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"

using namespace viaduct;

namespace {
PassageInput seed_model(double approach_m, double rail_element_m) {
  PassageInput in = parse_model(read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/skidtrask_ice2_moving_forces.json"));
  in.track->approach_m = approach_m;
  in.track->after_m = approach_m;
  in.track->rail_elements_per_sleeper = static_cast<int>(std::lround(in.track->sleeper_spacing_m / rail_element_m));
  in.solver.free_vibration_s = 0.0;
  return in;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// One passage, then — in the same iteration, so that both see the same machine — as many forward/back
// solves with CHOLMOD's factor of the same effective matrix as the passage has steps: the step's floor.
void moving_force_passage(benchmark::State& state, double approach_m, double rail_element_m) {
  const PassageInput in = seed_model(approach_m, rail_element_m);
  const StructureModel model = StructureModel::build(in.bridge, in.track);
  const double dt = in.solver.dt_s, b = in.solver.newmark_beta, g = in.solver.newmark_gamma;
  const SparseMatrix K_eff = model.stiffness() + (1 / (b * dt * dt)) * model.mass() + (g / (b * dt)) * model.damping();
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> chol(K_eff);
  Eigen::VectorXd rhs = Eigen::VectorXd::Ones(model.n_dofs()), x(model.n_dofs());
  PassageResult r;
  double passage_cpu = 0.0, floor_cpu = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_seconds();
    r = run_moving_force_passage(model, in, false);
    const double t1 = cpu_seconds();
    for (int k = 0; k < r.steps; ++k) {
      x = chol.solve(rhs);
      benchmark::DoNotOptimize(x.data());
    }
    passage_cpu += t1 - t0;
    floor_cpu += cpu_seconds() - t1;
    benchmark::DoNotOptimize(r.sections.data());
  }
  const double steps = double(r.steps) * state.iterations();
  state.counters["dofs"] = r.dofs;
  state.counters["steps"] = r.steps;
  state.counters["ns_per_dof_step"] = 1e9 * passage_cpu / (double(r.dofs) * steps);
  state.counters["step_cpu_us"] = 1e6 * passage_cpu / steps;  // set-up (factorisation) included
  state.counters["floor_cpu_us"] = 1e6 * floor_cpu / steps;
  state.counters["step_over_floor"] = passage_cpu / floor_cpu;
}

// The floor of a moving-force step: one pair of triangular solves with the prefactorised effective matrix.
// Issue 20: k moving-force passages on one model, speeds 200, 210, … km/h (so different lengths), one at a
// time and then as one block in the same iteration. moving_force_block/<approach>/<k>: approach 30 m, the
// seed track (0.2 m rail elements, 1 404 DOFs); 105 m with 0.1 m rail elements, 5 860 DOFs.
void moving_force_block(benchmark::State& state) {
  const int k = static_cast<int>(state.range(1));
  const double approach_m = static_cast<double>(state.range(0));
  const PassageInput in = seed_model(approach_m, approach_m > 30.0 ? 0.1 : 0.2);
  const StructureModel model = StructureModel::build(in.bridge, in.track);
  std::vector<PassageInput> cases(static_cast<std::size_t>(k), in);
  for (int c = 0; c < k; ++c) cases[c].speed_m_per_s = (200.0 + 10.0 * c) / 3.6;
  double alone = 0.0, block = 0.0, case_steps = 0.0;
  for (auto _ : state) {
    double t0 = cpu_seconds();
    case_steps = 0.0;
    for (const PassageInput& c : cases) case_steps += run_moving_force_passage(model, c, false).steps;
    alone += cpu_seconds() - t0;
    t0 = cpu_seconds();
    benchmark::DoNotOptimize(run_moving_force_passages(model, cases, false).data());
    block += cpu_seconds() - t0;
  }
  const double per = 1e9 / (static_cast<double>(state.iterations()) * case_steps * model.n_dofs());
  state.counters["alone_ns_per_dof_step"] = alone * per;
  state.counters["block_ns_per_dof_step_per_case"] = block * per;
  state.counters["speedup"] = alone / block;
  state.counters["dofs"] = model.n_dofs();
}

void triangular_solves_floor(benchmark::State& state, double approach_m, double rail_element_m) {
  const PassageInput in = seed_model(approach_m, rail_element_m);
  const StructureModel m = StructureModel::build(in.bridge, in.track);
  const double dt = in.solver.dt_s, b = in.solver.newmark_beta, g = in.solver.newmark_gamma;
  const SparseMatrix K_eff = m.stiffness() + (1 / (b * dt * dt)) * m.mass() + (g / (b * dt)) * m.damping();
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> chol(K_eff);
  Eigen::VectorXd rhs = Eigen::VectorXd::Ones(m.n_dofs()), x;
  for (auto _ : state) {
    x = chol.solve(rhs);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["dofs"] = m.n_dofs();
  state.counters["ns_per_dof"] =
      benchmark::Counter(double(m.n_dofs()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void assembly(benchmark::State& state) {
  const PassageInput in = seed_model(105.0, 0.1);
  for (auto _ : state) {
    StructureModel model = StructureModel::build(in.bridge, in.track);
    benchmark::DoNotOptimize(&model);
  }
}
}  // namespace

BENCHMARK_CAPTURE(moving_force_passage, seed_track_30m_approach_0p2m_rail, 30.0, 0.2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(moving_force_passage, about_6000_dofs_105m_approach_0p1m_rail, 105.0, 0.1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(moving_force_passage, about_12000_dofs_300m_approach_0p1m_rail, 300.0, 0.1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(triangular_solves_floor, seed_track_30m_approach_0p2m_rail, 30.0, 0.2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(triangular_solves_floor, about_6000_dofs_105m_approach_0p1m_rail, 105.0, 0.1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(triangular_solves_floor, about_12000_dofs_300m_approach_0p1m_rail, 300.0, 0.1)->Unit(benchmark::kMicrosecond);
BENCHMARK(assembly)->Unit(benchmark::kMillisecond);
BENCHMARK(moving_force_block)->ArgsProduct({{30, 105}, {1, 2, 4, 8, 16}})->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_MAIN();
