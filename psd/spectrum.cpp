#include "psd/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "psd/errors.hpp"

namespace viaduct::psd {

namespace {

Spectrum german(const std::string& name, double A_v) {
  Spectrum s;
  s.name = name;
  s.form = Form::german;
  // ORE/ERRI B176 German high-speed vertical-profile spectrum, as restated in the seed paper
  // (Cantero et al. 2016, Eq. 2) and ../shared/reference/eurocode-and-data.md §5.1 [V2]
  // (IrrPy, CNpsd, TTB-2D A04_Options.m citing Guo, Xia, De Roeck & Liu, Comput. Struct. 112–113
  // (2012) 205–216): Ωr = 0.0206 rad/m, Ωc = 0.8246 rad/m, A_v in m²·rad/m.
  s.A = A_v;
  s.c1 = 0.0206;                // Ωr [rad/m]
  s.c2 = 0.8246;                // Ωc [rad/m]
  s.source_lambda_min_m = 0.5;  // IrrPy range 0.5–80 m (fact sheet §5.1)
  s.source_lambda_max_m = 80.0;
  s.source = "German high-speed (ORE B176), seed Eq. 2; fact sheet §5.1 [V2]; one-sided in rad/m";
  return s;
}

Spectrum sncf(const std::string& name, double A) {
  Spectrum s;
  s.name = name;
  s.form = Form::sncf;
  // SNCF spectrum S(n) = A/(1 + n/n0)³, n0 = 0.0489 1/m; A = 0.509·308e-6 (good) or
  // 1.790·308e-6 m³ (poor): TTB-2D A04_Options.m citing Berawi, PhD thesis, FEUP (fact sheet §5.3
  // [V]). The seed (Eq. 1) gives A = 160 (good) / 550 (poor) in 1e-6 m³, i.e. 0.509·308 = 156.8 and
  // 1.790·308 = 551.3 rounded. Evaluated in cycles/m as TTB-2D does.
  s.A = A;
  s.c1 = 0.0489;                // n0 [cycles/m]
  s.source_lambda_min_m = 2.0;  // TTB-2D: 2–40 m
  s.source_lambda_max_m = 40.0;
  s.source = "SNCF, Berawi (FEUP) via TTB-2D; seed Eq. 1; fact sheet §5.3 [V]; one-sided in cycles/m";
  return s;
}

Spectrum fra_v2(const std::string& name, double A_v_cm2) {
  Spectrum s;
  s.name = name;
  s.form = Form::fra_v2;
  // FRA (US) spectrum, "v2" form S_Ω = k A_v Ωc²/(Ω²(Ω² + Ωc²)), k = 0.25, Ωc = 0.8245 rad/m, A_v in
  // cm²·rad/m: IrrPy "USA spectra" and TTB-2D "FRAv2" citing Berawi PhD (fact sheet §5.2 [V2]).
  // NOTE: TTB-2D evaluates this formula at n [cycles/m] and divides by 2π; that is not a change of
  // variable. We apply the change of variable Ω = 2πn (S = 2π S_Ω(2πn)), which reproduces the fact
  // sheet's D1 σ (class 6: 1.43 mm).
  s.A = A_v_cm2;
  s.c1 = 0.8245;                  // Ωc [rad/m]
  s.c2 = 0.25;                    // k [-]
  s.source_lambda_min_m = 1.524;  // 5 ft … 1000 ft
  s.source_lambda_max_m = 304.8;
  s.source = "FRA v2 form, Berawi (FEUP) via TTB-2D and IrrPy; fact sheet §5.2 [V2]; one-sided in rad/m";
  return s;
}

Spectrum fra_fryba(const std::string& name, double A) {
  Spectrum s;
  s.name = name;
  s.form = Form::fra_fryba;
  // FRA spectrum as given by Frýba, Dynamics of Railway Bridges (Academia Praha, 1996), in the form
  // S = A ω2²(ω² + ω1²)/(ω⁴(ω² + ω2²)) of the seed paper Eq. 3 with ω1 = 23.294e-3, ω2 = 13.123e-2
  // 1/m and A in m²/(1/m) (TTB-2D A04_Options.m rounds to 23.3e-3 and 13.1e-2; fact sheet §5.2 [V]).
  // Read, as TTB-2D does, with ω = n in cycles/m and S in m³, one-sided.
  s.A = A;
  s.c1 = 23.294e-3;  // ω1 [1/m], seed Eq. 3
  s.c2 = 13.123e-2;  // ω2 [1/m], seed Eq. 3
  s.source_lambda_min_m = 1.524;
  s.source_lambda_max_m = 304.8;
  s.source = "FRA per Fryba (1996), seed Eq. 3, TTB-2D; fact sheet §5.2 [V]; one-sided in cycles/m";
  return s;
}

}  // namespace

double density_cycles_from_rad(double S_omega) { return two_pi * S_omega; }

double evaluate(const Spectrum& s, double n) {
  switch (s.form) {
    case Form::sncf: {
      const double r = 1.0 + n / s.c1;
      return s.gain * s.A / (r * r * r);
    }
    case Form::german: {
      const double w = two_pi * n, w2 = w * w;
      const double Sw = s.A * s.c2 * s.c2 / ((w2 + s.c1 * s.c1) * (w2 + s.c2 * s.c2));
      return s.gain * density_cycles_from_rad(Sw);
    }
    case Form::fra_v2: {
      const double w = two_pi * n, w2 = w * w;
      const double Sw_cm2 = s.c2 * s.A * s.c1 * s.c1 / (w2 * (w2 + s.c1 * s.c1));
      return s.gain * density_cycles_from_rad(Sw_cm2 * 1e-4);  // cm² → m²
    }
    case Form::fra_fryba: {
      const double n2 = n * n;
      return s.gain * s.A * s.c2 * s.c2 * (n2 + s.c1 * s.c1) / (n2 * n2 * (n2 + s.c2 * s.c2));
    }
    case Form::table: {
      const auto& xs = s.table_n;
      const auto& ys = s.table_S;
      if (!(n >= xs.front() && n <= xs.back()))
        throw InvalidInput("psd", "table PSD evaluated at n = " + std::to_string(n) + " cycles/m, outside its range [" +
                                      std::to_string(xs.front()) + ", " + std::to_string(xs.back()) + "]: extend the table");
      auto it = std::upper_bound(xs.begin(), xs.end(), n);
      std::size_t i = static_cast<std::size_t>(it - xs.begin());
      if (i >= xs.size()) i = xs.size() - 1;
      const std::size_t j = i - 1;
      const double t = std::log(n / xs[j]) / std::log(xs[i] / xs[j]);
      return s.gain * std::exp(std::log(ys[j]) + t * (std::log(ys[i]) - std::log(ys[j])));
    }
  }
  return 0.0;  // unreachable
}

std::vector<std::string> preset_names() {
  std::vector<std::string> v = {"sncf_good", "sncf_poor", "german_low", "german_high"};
  for (int c = 1; c <= 6; ++c) v.push_back("fra_v2_class" + std::to_string(c));
  for (int c = 1; c <= 6; ++c) v.push_back("fra_fryba_class" + std::to_string(c));
  return v;
}

Spectrum make_preset(const std::string& name) {
  // German A_v [m²·rad/m]: low 4.032e-7, high 1.080e-6 (fact sheet §5.1 [V2]; seed Eq. 2).
  if (name == "german_low") return german(name, 4.032e-7);
  if (name == "german_high") return german(name, 1.080e-6);
  // SNCF A [m³]: fact sheet §5.3 [V] (TTB-2D).
  if (name == "sncf_good") return sncf(name, 0.509 * 308e-6);
  if (name == "sncf_poor") return sncf(name, 1.790 * 308e-6);
  // FRA v2 A_v [cm²·rad/m], classes 1–6: fact sheet §5.2 [V2].
  static const double fra_v2_A[6] = {1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339};
  // FRA per Frýba A [m³], classes 1–6: fact sheet §5.2 [V] (TTB-2D), seed Eq. 3.
  static const double fra_fryba_A[6] = {15.53e-8, 8.85e-8, 4.92e-8, 2.75e-8, 1.57e-8, 0.98e-8};
  for (int c = 1; c <= 6; ++c) {
    if (name == "fra_v2_class" + std::to_string(c)) return fra_v2(name, fra_v2_A[c - 1]);
    if (name == "fra_fryba_class" + std::to_string(c)) return fra_fryba(name, fra_fryba_A[c - 1]);
  }
  std::string list;
  for (const auto& p : preset_names()) list += (list.empty() ? "" : ", ") + p;
  throw InvalidInput("psd", "unknown PSD preset \"" + name + "\"; expected one of: " + list +
                                " (the Chinese TB/T 3352 spectrum is not provided: its constants are"
                                " unverified; pass it as {\"table\": [[n, S], ...]})");
}

Spectrum make_table(const std::vector<double>& n, const std::vector<double>& S) {
  if (n.size() != S.size()) throw InvalidInput("psd/table", "n and S must have the same length");
  if (n.size() < 2) throw InvalidInput("psd/table", "needs at least 2 rows [n_cycles_per_m, S_m2_per_cycle_per_m]");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string f = "psd/table/" + std::to_string(i);
    if (!(std::isfinite(n[i]) && n[i] > 0.0))
      throw InvalidInput(f, "n = " + std::to_string(n[i]) + ": must be finite and > 0 cycles/m");
    if (!(std::isfinite(S[i]) && S[i] > 0.0))
      throw InvalidInput(f, "S = " + std::to_string(S[i]) + ": must be finite and > 0 (log-log interpolation)");
    if (i > 0 && !(n[i] > n[i - 1])) throw InvalidInput(f, "n = " + std::to_string(n[i]) + ": n must be strictly increasing");
  }
  Spectrum s;
  s.name = "table";
  s.form = Form::table;
  s.table_n = n;
  s.table_S = S;
  s.source_lambda_min_m = 1.0 / n.back();
  s.source_lambda_max_m = 1.0 / n.front();
  s.source = "user table, one-sided, cycles/m, log-log interpolation";
  return s;
}

double domain_lo(const Spectrum& s) { return s.form == Form::table ? s.table_n.front() : 0.0; }
double domain_hi(const Spectrum& s) { return s.form == Form::table ? s.table_n.back() : std::numeric_limits<double>::infinity(); }

}  // namespace viaduct::psd
