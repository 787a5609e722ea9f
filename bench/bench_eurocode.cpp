// HSLM-A1 … A10 × 300 speeds on a 20 m simply supported bridge with the modal moving-force solver
// (eurocode/modal_solver.hpp), on 1 and 2 OpenMP threads; and the FE deck-acceleration band limit
// (eurocode/filter.hpp) on one section's history, interleaved with the zero-phase Butterworth it replaced
// (issue 17). Figures: bench/RESULTS.md, section "eurocode".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/structure.hpp"
#include "eurocode/filter.hpp"
#include "eurocode/modal_solver.hpp"

using namespace viaduct;
using namespace viaduct::eurocode;

namespace {

// 20 m span, 15 t/m, EI for n0 = 5 Hz; ζ = 1 %; modes up to max(30 Hz, 1.5 n0, n3) = 45 Hz (3 modes).
const StructureModel& model() {
  static const StructureModel m = [] {
    BridgeInput b;
    b.spans_m = {20.0};
    b.mass_kg_per_m = {15000.0};
    b.EI_Nm2 = {15000.0 * std::pow(5.0 * 2 * 400.0 / M_PI, 2)};
    b.element_m = 0.5;
    return StructureModel::build(b, std::nullopt);
  }();
  return m;
}

void BM_HslmEnvelope(benchmark::State& state) {
  ModalBasisOptions bo;
  bo.damping_ratio = 0.01;
  const ModalBasis basis = build_modal_basis(model(), bo);
  EnvelopeOptions eo;
  eo.trains = hslm_a_envelope_trains();
  // 300 speeds from 40 m/s to 1.2 × 300 km/h = 100 m/s.
  for (int k = 0; k < 300; ++k) eo.speeds_m_per_s.push_back(40.0 + 60.0 * k / 299.0);
  eo.run.sections_m = {5.0, 10.0, 15.0};  // quarter points and midspan
  eo.n_threads = static_cast<int>(state.range(0));
  double accel = 0;
  for (auto _ : state) {
    const EnvelopeResult r = run_modal_envelope(basis, eo);
    accel = r.sections[1].acceleration_ms2.value;
    benchmark::DoNotOptimize(accel);
  }
  state.counters["cases"] = 3000;
  state.counters["modes"] = basis.n_modes();
  state.counters["peak_acc_ms2"] = accel;
}
BENCHMARK(BM_HslmEnvelope)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// A modal campaign's passages (issue 41): the options a campaign's modal group runs with (campaigns
// modal_run_options: three sections, shear on one side, the reactions, one period of free vibration),
// its run-invariant tables built once (ModalPassagePlan), HSLM-A1 … A10 × 22 speeds 150–360 km/h on one
// thread: the case loop's arithmetic without the store.
void BM_ModalCampaignPassages(benchmark::State& state) {
  ModalBasisOptions bo;
  bo.damping_ratio = 0.015;
  const ModalBasis basis = build_modal_basis(model(), bo);
  ModalRunOptions o;
  o.sections_m = {5.0, 10.0, 15.0};
  o.free_vibration_s = 1.0 / basis.n0_hz;
  o.shear = o.reactions = true;
  const ModalPassagePlan plan(basis, o);
  const std::vector<EnvelopeTrain> trains = hslm_a_envelope_trains();
  double accel = 0;
  for (auto _ : state)
    for (const EnvelopeTrain& t : trains)
      for (int k = 0; k < 22; ++k) {
        const ModalPassageResult r = plan.run(t.axles, (150.0 + 10.0 * k) / 3.6, false);
        accel = std::max(accel, r.sections[1].max_abs_acceleration_ms2);
        benchmark::DoNotOptimize(accel);
      }
  state.counters["cases"] = benchmark::Counter(220.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["peak_acc_ms2"] = accel;
}
BENCHMARK(BM_ModalCampaignPassages)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// One section's acceleration history: ICE 2 at 300 km/h over the 36 m Skidträsk deck (≈ 4.7 s of passage),
// here a sum of the deck's first modes (3.9, 15.4, 36 Hz) and a 64 Hz one, sampled at f_s = 1/dt.
std::vector<double> history(double fs) {
  const int n = static_cast<int>(4.7 * fs);
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    x[i] = std::sin(2 * M_PI * 3.9 * t) + 0.3 * std::sin(2 * M_PI * 15.4 * t) + 0.5 * std::sin(2 * M_PI * 36.0 * t) +
           0.4 * std::sin(2 * M_PI * 64.0 * t);
  }
  return x;
}

// Arg: f_s in Hz (1111 = dt 0.9 ms of the smoke campaign's interaction cases, 4000 = dt 0.25 ms).
void BM_BandLimit(benchmark::State& state) {
  const double fs = static_cast<double>(state.range(0));
  const auto x = history(fs);
  const BandLimit d{36.27, fs};  // f_cut = n3 of the Skidträsk deck
  for (auto _ : state) benchmark::DoNotOptimize(max_abs(band_limited(x, d)));
  state.counters["samples"] = static_cast<double>(x.size());
  state.counters["taps"] = static_cast<double>(2 * band_limit_taps(d).size() - 1);
}
BENCHMARK(BM_BandLimit)->Arg(1111)->Arg(4000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The replaced filter, for the ratio: 4th-order Butterworth, bilinear with pre-warping, forward and
// backward (two biquads per pass), odd-reflection padding as before.
void BM_ButterworthReplaced(benchmark::State& state) {
  const double fs = static_cast<double>(state.range(0));
  const auto x = history(fs);
  const double K = std::tan(M_PI * 36.27 / fs);
  struct Sos {
    double b0, b1, b2, a1, a2;
  };
  std::vector<Sos> secs;
  for (int k = 1; k <= 2; ++k) {
    const double Q = 1.0 / (2.0 * std::sin(M_PI * (2 * k - 1) / 8.0)), norm = 1.0 / (1.0 + K / Q + K * K), b0 = K * K * norm;
    secs.push_back({b0, 2 * b0, b0, 2 * (K * K - 1) * norm, (1 - K / Q + K * K) * norm});
  }
  const int pad = std::min<int>(3 * 5 * static_cast<int>(std::ceil(fs / 36.27)), static_cast<int>(x.size()) - 1);
  for (auto _ : state) {
    std::vector<double> y;
    y.reserve(x.size() + 2 * pad);
    for (int i = pad; i >= 1; --i) y.push_back(2 * x[0] - x[i]);
    y.insert(y.end(), x.begin(), x.end());
    for (int i = 1; i <= pad; ++i) y.push_back(2 * x.back() - x[x.size() - 1 - i]);
    for (int pass = 0; pass < 2; ++pass) {
      for (const Sos& c : secs) {
        double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
        for (double& v : y) {
          const double o = c.b0 * v + c.b1 * x1 + c.b2 * x2 - c.a1 * y1 - c.a2 * y2;
          x2 = x1, x1 = v, y2 = y1, y1 = o, v = o;
        }
      }
      std::reverse(y.begin(), y.end());
    }
    benchmark::DoNotOptimize(max_abs(y));
  }
}
BENCHMARK(BM_ButterworthReplaced)->Arg(1111)->Arg(4000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
