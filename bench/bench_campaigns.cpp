// The seed's §4.2 wavelength study at reduced size through the whole campaign pipeline
// (campaigns/run/runner.hpp: parse, expand, prepare, OpenMP over cases, SQLite store, exports, checks):
// cases per minute on 1 and 2 threads, parallel efficiency, and peak memory per thread.
//
// Reduced: 3 realisations × 4 band sets (smooth, D1, D1+D2, D1+D2+D3; the smooth set has one) × 7 speeds
// (100…400 km/h) = 70 interaction cases; a 3-vehicle ICE 2 (power car + 2 coaches) instead of the full
// 14, a 100 m approach instead of 300 m, dt = 1 ms. German low, σ = 0.4 mm in D1, scale_exact.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <map>
#include <sys/resource.h>

#include "campaigns/run/runner.hpp"

namespace {

nlohmann::json study(int realisations = 3) {
  nlohmann::json j = nlohmann::json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "bench: seed §4.2 at reduced size",
 "bridge": {"spans_m": [36.0], "EI_Nm2": 172200000000.0, "mass_kg_per_m": 15575, "damping_ratio": 0.005, "element_m": 0.6},
 "track": {"preset": "zhai2004", "approach_m": 100.0, "after_m": 50.0, "rail_element_m": 0.2},
 "interaction_solver": {"dt_s": 0.001, "free_vibration_s": 0.5},
 "outputs": {"sections_m": [18.0], "wheels": [0]},
 "speeds": {"from_kmh": 100, "to_kmh": 400, "step_kmh": 50},
 "trains": [{"name": "ice2", "interaction": true,
             "trains": [{"name": "ICE2x3", "train": {"name": "ICE2x3", "vehicles": ["ICE2_power_car", {"preset": "ICE2_coach", "repeat": 2}]}}]}],
 "irregularities": {"smooth": true, "psd": "german_low", "bands": ["D1", ["D1", "D2"], ["D1", "D2", "D3"]],
                    "sigma_mm": 0.4, "realisations": 3, "seed": 42, "dx_m": 0.1},
 "checks": {"line_speed_kmh": 300}
})");
  j["irregularities"]["realisations"] = realisations;
  return j;
}
// smooth once + 3 band sets × realisations, each at 7 speeds.
int cases_of(int realisations) { return 7 * (1 + 3 * realisations); }

// VmRSS / VmHWM of /proc/self/status in MiB.
double status_mib(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;  // kB
  return 0.0;
}
// User + system CPU seconds of the whole process so far (getrusage(2)).
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}
// Linux resets the peak RSS (VmHWM) to the current RSS on writing "5" to clear_refs (proc(5)).
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

std::map<int, double> seconds_by_threads, cpu_by_threads;

struct RunTimes {
  double wall_s = 0.0, cpu_s = 0.0;
  bool ok = false;
};
// One whole campaign run into a fresh folder (removed again afterwards).
RunTimes run_study(const std::string& folder, int threads, int realisations = 3) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::remove_all(dir);
  viaduct::campaigns::RunOptions o;
  o.output_dir = dir.string();
  o.threads = threads;
  o.quiet = true;
  RunTimes t;
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const int status = viaduct::campaigns::run_campaign_cli(study(realisations), o);
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.cpu_s = cpu_seconds() - cpu0;
  t.ok = status == 0 || status == 1;
  std::filesystem::remove_all(dir);
  return t;
}

void BM_campaign(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  reset_peak_rss();
  const double rss_before = status_mib("VmRSS");
  double seconds = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const RunTimes t = run_study("viaduct-bench-campaigns-" + std::to_string(threads), threads);
    seconds = t.wall_s;
    cpu = t.cpu_s;
    if (!t.ok) state.SkipWithError("campaign run failed");
  }
  const double n_cases = cases_of(3);
  seconds_by_threads[threads] = seconds;
  cpu_by_threads[threads] = cpu;
  state.counters["cases"] = n_cases;
  state.counters["cases_per_min"] = n_cases / seconds * 60.0;
  // The efficiency splits into the threads' busy share (idle time: serial phases, the end of the loop)
  // and the CPU time per case against one thread (a core slowed by the other: shared cache, memory, host).
  state.counters["cpu_s"] = cpu;
  state.counters["busy_share"] = cpu / (threads * seconds);
  if (seconds_by_threads.count(1) && threads > 1) {
    state.counters["parallel_efficiency"] = seconds_by_threads[1] / (threads * seconds);
    state.counters["cpu_per_case_vs_1_thread"] = cpu / cpu_by_threads[1];
  }
  const double peak = status_mib("VmHWM");
  state.counters["peak_rss_MiB"] = peak;
  // The peak over the RSS before the run, per thread: the shared models once plus each thread's own
  // state, profile and (for the filter) history — an upper bound on the memory one more thread needs.
  state.counters["peak_growth_per_thread_MiB"] = (peak - rss_before) / threads;
}

// Parallel efficiency from interleaved pairs (1 thread, then 2) so that both see the same machine: on a
// shared VM a lone run's speed drifts by ±20 % within minutes. Reports the median pair and its spread.
void BM_campaign_efficiency_pairs(benchmark::State& state) {
  const int pairs = static_cast<int>(state.range(0));
  std::vector<double> efficiency, busy;
  for (auto _ : state) {
    for (int k = 0; k < pairs; ++k) {
      const RunTimes one = run_study("viaduct-bench-pairs-1", 1), two = run_study("viaduct-bench-pairs-2", 2);
      if (!one.ok || !two.ok) state.SkipWithError("campaign run failed");
      busy.push_back(two.cpu_s / (2 * two.wall_s));
      efficiency.push_back(one.wall_s / (2 * two.wall_s));
    }
  }
  std::sort(efficiency.begin(), efficiency.end());
  std::sort(busy.begin(), busy.end());
  state.counters["efficiency_median"] = efficiency[efficiency.size() / 2];
  state.counters["efficiency_min"] = efficiency.front();
  state.counters["efficiency_max"] = efficiency.back();
  state.counters["busy_share_median"] = busy[busy.size() / 2];
}

// Growth: campaign time against cases (1, 3, 6 realisations: 28, 70, 133 cases) on 2 threads.
void BM_campaign_growth(benchmark::State& state) {
  const int realisations = static_cast<int>(state.range(0));
  double seconds = 0.0;
  for (auto _ : state) {
    const RunTimes t = run_study("viaduct-bench-growth-" + std::to_string(realisations), 2, realisations);
    seconds = t.wall_s;
    if (!t.ok) state.SkipWithError("campaign run failed");
  }
  state.counters["cases"] = cases_of(realisations);
  state.counters["seconds_per_case"] = seconds / cases_of(realisations);
}

}  // namespace

BENCHMARK(BM_campaign_growth)->Arg(1)->Arg(3)->Arg(6)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_campaign)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_campaign_efficiency_pairs)->Arg(5)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
