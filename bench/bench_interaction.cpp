// Interaction passage (performance issue, targets 1, 2 and 6): the seed's §3 case, ICE 2 on the 36 m
// Skidträsk bridge with the Zhai track, 0.2 m rail elements, 0.6 m bridge elements, dt = 0.45 ms, 30 m
// approach, 300 km/h.
//   interaction_passage      the production solver; its step beside the floor of a direct method on the
//                            same system, timed in the same run: one KLU numeric refactorisation
//                            (klu_refactor, symbolic analysis done once) plus one klu_solve of the whole
//                            coupled step matrix (structure + vehicles) mid-passage; ratio = step / floor.
//   rebuild_every_step       the published Matlab models' method (assemble, analyse, factorise and
//                            solve the whole coupled system each step), over the first 0.25 s, beside
//                            the production solver over the same 0.25 s; speedup = their ratio.
//   growth_*                 passage time against DOFs (approach length, rail mesh) and vehicles.
//   block/<approach>/<k>     issue 20: k cases of one train and speed on k different rails (the first
//                            smooth) advanced together, beside the same k cases run one at a time in the
//                            same iteration; per-case time, ns per DOF-step per case and the speed-up.
//                            Approach 30 m: the seed model (1 484 DOFs); 180 m: 5 484 DOFs.
#include <benchmark/benchmark.h>
#include <klu.h>

#include <chrono>
#include <cmath>
#include <vector>
#include <fstream>
#include <string>

#include "engine/coupled_passage.hpp"
#include "model_file/model_json.hpp"
#include "engine/newmark.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/structure.hpp"
#include "engine/substitution_kernels.hpp"
#include "engine/train_model.hpp"

using namespace viaduct;

namespace {
PassageInput seed_case() {
  return parse_model(read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/skidtrask_ice2_interaction.json"));
}

InteractionInput interaction_input(const PassageInput& in) {
  InteractionInput ii;
  ii.speed_m_per_s = in.speed_m_per_s;
  ii.solver = in.solver;
  ii.solver.free_vibration_s = 0.0;
  ii.outputs.sections_m = {18.0};
  return ii;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// VmRSS / VmHWM of /proc/self/status in MiB; writing "5" to clear_refs resets the peak (proc(5)).
double status_mib(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;
  return 0.0;
}
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

// CPU time of one klu_refactor + klu_solve of A [µs], best of 5 batches of 200.
double direct_step_floor_us(const SparseMatrix& A_in) {
  SparseMatrix A = A_in;
  A.makeCompressed();
  const int n = static_cast<int>(A.rows());
  klu_common c;
  klu_defaults(&c);
  klu_symbolic* sym = klu_analyze(n, A.outerIndexPtr(), A.innerIndexPtr(), &c);
  klu_numeric* num = klu_factor(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), sym, &c);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  double best = 1e30;
  for (int batch = 0; batch < 5; ++batch) {
    const double t0 = cpu_seconds();
    for (int k = 0; k < 200; ++k) {
      klu_refactor(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), sym, num, &c);
      b.setOnes();
      klu_solve(sym, num, n, 1, b.data(), &c);
      benchmark::DoNotOptimize(b.data());
    }
    best = std::min(best, (cpu_seconds() - t0) / 200 * 1e6);
  }
  klu_free_numeric(&num, &c);
  klu_free_symbolic(&sym, &c);
  return best;
}

void interaction_passage(benchmark::State& state) {
  const PassageInput in = seed_case();
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel train = TrainModel::build(*in.train);
  const InteractionInput ii = interaction_input(in);
  PassageResult r;
  double cpu = 0.0, rss_before = 0.0, peak = 0.0;
  for (auto _ : state) {
    reset_peak_rss();
    rss_before = status_mib("VmRSS");
    const double t0 = cpu_seconds();
    r = run_interaction_passage(s, train, ii, false);
    cpu = cpu_seconds() - t0;
    peak = status_mib("VmHWM");
    benchmark::DoNotOptimize(r.sections.data());
  }
  // Memory one passage (one campaign thread) needs on top of the shared model: factors, state, caches.
  state.counters["passage_peak_MiB"] = peak - rss_before;
  // The floor: the whole step matrix with the leading wheel 60 m into the model (bridge loaded).
  const double x_mid = s.running_beam().x_begin() + 60.0;
  const double floor_us = direct_step_floor_us(coupled_step_matrix(s, train, x_mid, ii.speed_m_per_s, ii.solver));
  const double step_us = 1e6 * cpu / r.steps;
  state.counters["dofs"] = r.dofs;
  state.counters["steps"] = r.steps;
  state.counters["step_cpu_us"] = step_us;
  state.counters["floor_cpu_us"] = floor_us;
  state.counters["step_over_floor"] = step_us / floor_us;
  state.counters["ns_per_dof_step"] = 1e3 * step_us / r.dofs;
}

void rebuild_every_step(benchmark::State& state) {
  const PassageInput in = seed_case();
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel train = TrainModel::build(*in.train);
  InteractionInput ii = interaction_input(in);
  ii.duration_s = 0.25;
  InteractionInput naive = ii;
  naive.reference_rebuild_every_step = true;
  double cpu_naive = 0.0, cpu_fast = 0.0;
  int steps = 0;
  for (auto _ : state) {
    // Interleaved, summed over the iterations: both methods see the same machine.
    double t0 = cpu_seconds();
    const PassageResult a = run_interaction_passage(s, train, naive, false);
    cpu_naive += cpu_seconds() - t0;
    t0 = cpu_seconds();
    const PassageResult b = run_interaction_passage(s, train, ii, false);
    cpu_fast += cpu_seconds() - t0;
    steps = a.steps;
    benchmark::DoNotOptimize(b.sections.data());
  }
  state.counters["steps"] = steps;
  state.counters["naive_step_cpu_us"] = 1e6 * cpu_naive / (double(steps) * state.iterations());
  state.counters["fast_step_cpu_us"] = 1e6 * cpu_fast / (double(steps) * state.iterations());
  state.counters["speedup"] = cpu_naive / cpu_fast;
}

// Growth: approach (and exit) length, rail element length, vehicles in the train.
void growth(benchmark::State& state, double approach_m, double rail_element_m, int vehicles) {
  PassageInput in = seed_case();
  in.track->approach_m = approach_m;
  in.track->after_m = approach_m;
  in.track->rail_elements_per_sleeper = static_cast<int>(std::lround(in.track->sleeper_spacing_m / rail_element_m));
  TrainInput t = *in.train;
  if (vehicles > 0) t.vehicles.resize(vehicles);
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel train = TrainModel::build(t);
  InteractionInput ii = interaction_input(in);
  ii.duration_s = 1.0;  // same number of steps at every size: time per step
  PassageResult r;
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_seconds();
    r = run_interaction_passage(s, train, ii, false);
    cpu = cpu_seconds() - t0;
  }
  int on_model = 0;
  for (const Wheel& w : train.wheels()) on_model += w.offset_m <= s.running_beam().x_end() - s.running_beam().x_begin();
  state.counters["dofs"] = r.dofs;
  state.counters["wheels"] = static_cast<double>(train.wheels().size());
  state.counters["step_cpu_us"] = 1e6 * cpu / r.steps;
  state.counters["ns_per_dof_step"] = 1e9 * cpu / r.steps / r.dofs;
}
// Rail c: smooth for c = 0, else two waves of its own (the block's cases differ only there).
IrregularityProfile bench_rail(int c, double x0, double x1) {
  if (c == 0) return {};
  return IrregularityProfile::sample(
      [c](double x) {
        return 2e-4 * std::sin(2 * M_PI * x / (3.0 + 0.37 * c) + c) + 1e-3 * std::sin(2 * M_PI * x / 25.0 + 0.5 * c);
      },
      x0, x1, 0.05);
}

void block(benchmark::State& state) {
  const double approach_m = static_cast<double>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  PassageInput in = seed_case();
  in.track->approach_m = approach_m;
  in.track->after_m = approach_m;
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel train = TrainModel::build(*in.train);
  InteractionInput ii = interaction_input(in);
  ii.duration_s = 1.0;
  std::vector<InteractionInput> cases(static_cast<std::size_t>(k), ii);
  const double x0 = s.running_beam().x_begin() - train.length_m() - 10, x1 = s.running_beam().x_end() + 10;
  for (int c = 0; c < k; ++c) cases[c].irregularity = bench_rail(c, x0, x1);
  double cpu_alone = 0.0, cpu_block = 0.0;
  int steps = 0, dofs = 0;
  for (auto _ : state) {
    // Interleaved: the k cases one at a time, then the same k together.
    double t0 = cpu_seconds();
    for (int c = 0; c < k; ++c) {
      const PassageResult r = run_interaction_passage(s, train, cases[c], false);
      steps = r.steps;
      dofs = r.dofs;
    }
    cpu_alone += cpu_seconds() - t0;
    t0 = cpu_seconds();
    const auto b = run_interaction_passages(s, train, cases, false);
    cpu_block += cpu_seconds() - t0;
    benchmark::DoNotOptimize(b.data());
  }
  const double n = static_cast<double>(state.iterations()) * k;
  state.counters["dofs"] = dofs;
  state.counters["alone_case_ms"] = 1e3 * cpu_alone / n;
  state.counters["block_case_ms"] = 1e3 * cpu_block / n;
  state.counters["block_ns_per_dof_step_per_case"] = 1e9 * cpu_block / n / steps / dofs;
  state.counters["alone_ns_per_dof_step"] = 1e9 * cpu_alone / n / steps / dofs;
  state.counters["speedup"] = cpu_alone / cpu_block;
}
// The substitution kernels alone on the seed model's track–bridge step matrix: one Newmark step's forward
// and backward substitutions for k columns, the build's instruction set and AVX2 interleaved (200 steps
// each, alternating, 5 rounds): ns per DOF-step per column, and the ratio.
void kernels_sets(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const PassageInput in = seed_case();
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const NewmarkRecurrence r(in.solver.dt_s, in.solver.newmark_beta, in.solver.newmark_gamma);
  const NewmarkSystem f(s.mass(), s.damping(), s.stiffness(), r, FillOrdering::metis);
  const kernels::FactorArrays a = f.arrays();
  const std::size_t nk = static_cast<std::size_t>(f.size()) * k;
  // Cache-line aligned, as the blocks' vectors are (kernels::BlockVector).
  kernels::BlockVector F(nk, 1e-3), U(nk, 0.0), W1(nk, 0.0), W2(nk, 0.0), Z(nk);
  std::vector<double> worst(static_cast<std::size_t>(k));
  const std::vector<const kernels::KernelSet*> sets = kernels::kernel_sets();  // build, avx2, avx512 (what this CPU runs)
  std::vector<double> cpu(sets.size(), 0.0);
  constexpr int steps = 200;
  for (auto _ : state)
    for (int round = 0; round < 5; ++round)
      for (std::size_t m = 0; m < sets.size(); ++m) {
        const double t0 = cpu_seconds();
        for (int i = 0; i < steps; ++i) {
          sets[m]->forward_newmark(k, a, F.data(), W1.data(), W2.data(), Z.data());
          sets[m]->backward_newmark(k, a, Z.data(), r, U.data(), W1.data(), W2.data(), worst.data());
        }
        cpu[m] += cpu_seconds() - t0;
        benchmark::DoNotOptimize(U.data());
      }
  const double per = 1e9 / (static_cast<double>(state.iterations()) * 5 * steps * k * f.size());
  for (std::size_t m = 0; m < sets.size(); ++m) {
    state.counters[std::string(sets[m]->name) + "_ns_per_dof_step_per_column"] = cpu[m] * per;
    if (m > 0) state.counters[std::string("build_over_") + sets[m]->name] = cpu[0] / cpu[m];
  }
}

// The block alone (for profiles: perf record … --benchmark_filter=block_only).
void block_only(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const PassageInput in = seed_case();
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel train = TrainModel::build(*in.train);
  InteractionInput ii = interaction_input(in);
  ii.duration_s = 1.0;
  std::vector<InteractionInput> cases(static_cast<std::size_t>(k), ii);
  const double x0 = s.running_beam().x_begin() - train.length_m() - 10, x1 = s.running_beam().x_end() + 10;
  for (int c = 0; c < k; ++c) cases[c].irregularity = bench_rail(c, x0, x1);
  for (auto _ : state) benchmark::DoNotOptimize(run_interaction_passages(s, train, cases, false).data());
}
}  // namespace

BENCHMARK(interaction_passage)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(rebuild_every_step)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(growth, approach_30m, 30.0, 0.2, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, approach_100m, 100.0, 0.2, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, approach_300m, 300.0, 0.2, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, rail_0p2m, 30.0, 0.2, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, rail_0p1m, 30.0, 0.1, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, rail_0p05m, 30.0, 0.05, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, vehicles_3_approach_300m, 300.0, 0.2, 3)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, vehicles_7_approach_300m, 300.0, 0.2, 7)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(growth, vehicles_14_approach_300m, 300.0, 0.2, 14)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(block)->ArgsProduct({{30, 180}, {1, 2, 4, 8, 16}})->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(kernels_sets)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(block_only)->Arg(1)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
