// Benchmark of psd realisations (issue 4): 1000 realisations of a 600 m profile at dx = 0.05 m
// (German low, nested D1+D2+D3, scale_exact to 0.4 mm in D1 as in seed §4.2), and a single one.
// Peak resident memory (getrusage ru_maxrss) is reported as a counter.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "psd/bands.hpp"
#include "psd/realisation.hpp"
#include "psd/spectrum.hpp"

namespace {

namespace psd = viaduct::psd;

psd::ProfileOptions options(bool derivatives) {
  psd::ProfileOptions o;
  o.spectrum = psd::make_preset("german_low");
  o.bands = psd::nested_bands(3);
  o.length_m = 600.0;
  o.dx_m = 0.05;
  o.scaling = psd::Scaling::scale_exact;
  o.target_sigma_m = 0.4e-3;  // seed §4.2
  o.derivatives = derivatives;
  return o;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kB
}

void BM_make_plan(benchmark::State& state) {
  const psd::ProfileOptions o = options(false);
  for (auto _ : state) benchmark::DoNotOptimize(psd::make_plan(o));
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_single_realisation(benchmark::State& state) {
  const psd::ProfileOptions o = options(state.range(0) != 0);
  const psd::SynthesisPlan plan = psd::make_plan(o);
  std::uint64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(psd::realise(plan, 2016, k++));
  state.counters["n_fft"] = static_cast<double>(plan.n_fft);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// 1000 realisations, each consumed (σ accumulated) and released, as a campaign would.
void BM_1000_realisations(benchmark::State& state) {
  const psd::ProfileOptions o = options(state.range(0) != 0);
  for (auto _ : state) {
    const psd::SynthesisPlan plan = psd::make_plan(o);  // plan included in the timing
    psd::Profile p;                                     // storage reused across realisations
    double acc = 0.0;
    for (std::uint64_t k = 0; k < 1000; ++k) {
      psd::realise(plan, 2016, k, p);
      acc += p.z_m[6000];
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK(BM_make_plan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_single_realisation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_1000_realisations)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
