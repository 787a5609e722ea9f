#include "eurocode/speed_range.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "eurocode/trains.hpp"

namespace viaduct::eurocode {

std::vector<double> hslm_a_wavelengths_m() {
  std::vector<double> d;
  for (const auto& p : hslm_a_table()) d.push_back(p.coach_length_m);
  return d;
}

double round_kmh(double kmh) { return std::round(kmh * 1e6) / 1e6; }

double speed_kmh(double v) { return round_kmh(v * 3.6); }

SpeedRange design_speed_range(const SpeedRangeOptions& o) {
  if (!(o.max_line_speed_m_per_s > 0)) throw std::invalid_argument("speed range: max line speed must be > 0");
  if (!(o.step_m_per_s > 0)) throw std::invalid_argument("speed range: step must be > 0");
  if (!(o.min_speed_m_per_s > 0)) throw std::invalid_argument("speed range: minimum speed must be > 0");
  if (!(o.max_speed_factor > 0)) throw std::invalid_argument("speed range: max speed factor must be > 0");
  if (o.max_order < 1) throw std::invalid_argument("speed range: max_order must be >= 1");
  SpeedRange r;
  r.min_m_per_s = o.min_speed_m_per_s;
  r.max_m_per_s = o.max_speed_factor * o.max_line_speed_m_per_s;
  if (r.max_m_per_s < r.min_m_per_s) throw std::invalid_argument("speed range: 1.2 × max line speed is below the minimum speed");

  // The grid in km/h: exact decimals (round_kmh), then m/s.
  const double step_kmh = round_kmh(o.step_m_per_s * 3.6), min_kmh = round_kmh(r.min_m_per_s * 3.6);
  const double max_kmh = round_kmh(r.max_m_per_s * 3.6);
  std::vector<double> kmh;
  const long n = static_cast<long>(std::floor((max_kmh - min_kmh) / step_kmh + 1e-9));
  for (long k = 0; k <= n; ++k) kmh.push_back(round_kmh(min_kmh + static_cast<double>(k) * step_kmh));
  kmh.push_back(max_kmh);

  const bool refine = o.refine_step_m_per_s > 0 && o.refine_halfwidth_m_per_s > 0;
  const double rstep_kmh = refine ? round_kmh(o.refine_step_m_per_s * 3.6) : 0.0;
  const double finest_kmh = refine ? std::min(step_kmh, rstep_kmh) : step_kmh;
  std::vector<double> resonant_kmh;
  for (double f : o.frequencies_hz) {
    if (!(f > 0)) throw std::invalid_argument("speed range: frequencies must be > 0");
    for (double lambda : o.wavelengths_m) {
      if (!(lambda > 0)) throw std::invalid_argument("speed range: wavelengths must be > 0");
      for (int i = 1; i <= o.max_order; ++i) {
        ResonantSpeed rs{f * lambda / i, f, lambda, i, false};
        rs.in_range = rs.speed_m_per_s >= r.min_m_per_s && rs.speed_m_per_s <= r.max_m_per_s;
        r.resonances.push_back(rs);
        if (!rs.in_range) continue;
        const double res_kmh = rs.speed_m_per_s * 3.6;
        resonant_kmh.push_back(std::round(res_kmh * 10.0) / 10.0);  // 0.1 km/h
        if (!refine) continue;
        // Window: the multiples of the refine step within ± halfwidth of the resonance.
        const double half = o.refine_halfwidth_m_per_s * 3.6;
        const long k0 = static_cast<long>(std::ceil((res_kmh - half) / rstep_kmh - 1e-9));
        const long k1 = static_cast<long>(std::floor((res_kmh + half) / rstep_kmh + 1e-9));
        for (long k = k0; k <= k1; ++k) {
          const double s = round_kmh(static_cast<double>(k) * rstep_kmh);
          if (s >= min_kmh && s <= max_kmh) kmh.push_back(s);
        }
      }
    }
  }
  std::sort(kmh.begin(), kmh.end());
  kmh.erase(std::unique(kmh.begin(), kmh.end()), kmh.end());
  // A resonant speed joins the grid unless a grid speed lies within a quarter of the finest step (at
  // most 0.25 km/h: without refinement the resonance itself must stay).
  const double tol = std::min(0.25 * finest_kmh, 0.25);
  std::vector<double> extra;
  for (double s : resonant_kmh) {
    if (s < min_kmh || s > max_kmh) continue;
    const auto it = std::lower_bound(kmh.begin(), kmh.end(), s);
    const bool near = (it != kmh.end() && *it - s < tol) || (it != kmh.begin() && s - *(it - 1) < tol);
    const bool dup = std::any_of(extra.begin(), extra.end(), [&](double e) { return std::abs(e - s) < tol; });
    if (!near && !dup) extra.push_back(s);
  }
  kmh.insert(kmh.end(), extra.begin(), extra.end());
  std::sort(kmh.begin(), kmh.end());
  r.speeds_m_per_s.clear();
  for (double s : kmh) r.speeds_m_per_s.push_back(s / 3.6);
  std::stable_sort(r.resonances.begin(), r.resonances.end(),
                   [](const ResonantSpeed& a, const ResonantSpeed& b) { return a.speed_m_per_s < b.speed_m_per_s; });
  return r;
}

nlohmann::json to_json(const SpeedRange& r) {
  nlohmann::json j;
  j["min_m_per_s"] = r.min_m_per_s;
  j["max_m_per_s"] = r.max_m_per_s;
  j["speeds_m_per_s"] = r.speeds_m_per_s;
  std::vector<double> kmh;
  for (double v : r.speeds_m_per_s) kmh.push_back(speed_kmh(v));
  j["speeds_kmh"] = kmh;
  nlohmann::json res = nlohmann::json::array();
  for (const ResonantSpeed& s : r.resonances)
    res.push_back({{"speed_m_per_s", s.speed_m_per_s},
                   {"speed_kmh", speed_kmh(s.speed_m_per_s)},
                   {"frequency_hz", s.frequency_hz},
                   {"wavelength_m", s.wavelength_m},
                   {"i", s.order},
                   {"in_range", s.in_range}});
  j["resonances"] = res;
  j["clause"] =
      "EN 1991-2 6.4.6.2: up to 1.2 x the maximum line speed (confirmed in part, fact sheet [Vs]); the 40 m/s "
      "lower bound unverified; steps are our choice";
  return j;
}

double train_load_spectrum(const std::vector<Axle>& axles, double lambda_m) {
  double re = 0.0, im = 0.0, total = 0.0;
  for (const Axle& a : axles) {
    const double phase = 2.0 * M_PI * a.offset_m / lambda_m;
    re += a.load_N * std::cos(phase);
    im += a.load_N * std::sin(phase);
    total += a.load_N;
  }
  return total > 0 ? std::hypot(re, im) / total : 0.0;
}

std::vector<TrainWavelength> train_resonance_wavelengths(const std::vector<Axle>& axles, double lambda_min_m, double lambda_max_m,
                                                         double fraction_of_largest, int max_count) {
  std::vector<TrainWavelength> out;
  if (axles.empty() || !(lambda_min_m > 0) || !(lambda_max_m > lambda_min_m) || max_count < 1) return out;
  // A geometric grid fine against the narrowest peak: N coaches at λ = D/i are about 1/(N·i) wide
  // (relative); 2·10⁻⁴ resolves N·i up to 500. At most 10⁵ points (a range of e^20).
  const double ratio = 1.0 + 2e-4;
  const int n = std::min(100000, static_cast<int>(std::ceil(std::log(lambda_max_m / lambda_min_m) / std::log(ratio))) + 1);
  std::vector<double> lam(static_cast<std::size_t>(n)), amp(lam.size());
  for (int k = 0; k < n; ++k) {
    lam[k] = k + 1 == n ? lambda_max_m : lambda_min_m * std::pow(ratio, k);
    amp[k] = train_load_spectrum(axles, lam[k]);
  }
  const double largest = *std::max_element(amp.begin(), amp.end());
  for (int k = 1; k + 1 < n; ++k) {
    if (!(amp[k] > amp[k - 1] && amp[k] >= amp[k + 1]) || amp[k] < fraction_of_largest * largest) continue;
    // Golden-section search on the bracket [λ_{k−1}, λ_{k+1}] (A is smooth there).
    double a = lam[k - 1], b = lam[k + 1];
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = train_load_spectrum(axles, x1), f2 = train_load_spectrum(axles, x2);
    for (int it = 0; it < 60 && b - a > 1e-12 * b; ++it) {
      if (f1 < f2) {
        a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = train_load_spectrum(axles, x2);
      } else {
        b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = train_load_spectrum(axles, x1);
      }
    }
    const double x = 0.5 * (a + b);
    out.push_back({x, std::max(amp[k], train_load_spectrum(axles, x))});
  }
  // The largest max_count, then in increasing λ.
  std::stable_sort(out.begin(), out.end(),
                   [](const TrainWavelength& p, const TrainWavelength& q) { return p.amplitude > q.amplitude; });
  if (out.size() > static_cast<std::size_t>(max_count)) out.resize(static_cast<std::size_t>(max_count));
  std::sort(out.begin(), out.end(),
            [](const TrainWavelength& p, const TrainWavelength& q) { return p.wavelength_m < q.wavelength_m; });
  return out;
}

}  // namespace viaduct::eurocode
