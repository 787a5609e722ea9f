#pragma once
// Vertical track-irregularity power spectral densities (PSD).
//
// ONE INTERNAL CONVENTION (used by every function of viaduct::psd):
//   S(n) is ONE-SIDED, over spatial frequency n in CYCLES PER METRE (n = 1/λ), in m²/(cycle/m) = m³,
//   and the variance of the profile in a band is   σ² = ∫_{n_lo}^{n_hi} S(n) dn.
//
// Each preset is written below in the variable and units of its literature source, and converted
// into the internal convention exactly once, in evaluate():
//   * a source in Ω [rad/m] with σ² = ∫ S_Ω dΩ becomes  S(n) = 2π · S_Ω(2π n)
//     (change of variable Ω = 2πn, dΩ = 2π dn; the variance is unchanged);
//   * a source already in n [cycles/m] is used as is.
// Sidedness of each source (all read as one-sided; see docs/psd.md):
//   German, FRA v2: one-sided in Ω. With that reading German low/high give σ ≈ 0.98 / 1.61 mm in D1,
//     the values of ../shared/reference/eurocode-and-data.md §5.1 [C], and TTB-2D's rescaling factor
//     (0.4/0.9843)² to reach the seed's 0.4 mm (TTB-2D A04_Options.m) confirms 0.98 mm; FRA v2 class 6
//     gives 1.43 mm as in §5.2 [C]. A two-sided reading would multiply σ by √2.
//   SNCF, FRA (Frýba form): one-sided in n, as TTB-2D evaluates them (B19_GenerateProfile.m feeds
//     the value at n = k/(N dx) in m³ and halves it to build the two-sided DFT spectrum).
// The Chinese TB/T 3352-2014 spectrum is NOT provided: its constants (fact sheet §5.4) are flagged
// [M?] and could not be verified in an independent source. Use a table (make_table) instead.
#include <numbers>
#include <string>
#include <vector>

namespace viaduct::psd {

// Radians per cycle: Ω = 2π n, the factor between the sources' two variables above.
inline constexpr double two_pi = 2.0 * std::numbers::pi;

// Which literature formula a Spectrum evaluates.
enum class Form {
  sncf,       // S(n) = A / (1 + n/n0)³                                 (n in cycles/m, S in m³)
  german,     // S_Ω(Ω) = A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²))                 (Ω in rad/m, S in m²/(rad/m))
  fra_v2,     // S_Ω(Ω) = k A Ωc² / (Ω² (Ω² + Ωc²))                      (Ω in rad/m, S in cm²/(rad/m))
  fra_fryba,  // S(n) = A ω2² (n² + ω1²) / (n⁴ (n² + ω2²))                (n in cycles/m, S in m³)
  table,      // user table (n_i, S_i), log–log interpolation         (internal convention)
};

// A PSD. Plain data: the constants are stored in the units of the source formula (see Form);
// evaluate() performs the single conversion into the internal convention.
struct Spectrum {
  std::string name;  // preset name ("german_low", ...) or "table"
  Form form = Form::table;
  double A = 0.0;               // amplitude coefficient, units of the source (see Form)
  double c1 = 0.0;              // sncf: n0 [cycles/m]; german: Ωr [rad/m]; fra_v2: Ωc [rad/m]; fra_fryba: ω1
  double c2 = 0.0;              // german: Ωc [rad/m]; fra_v2: k [-]; fra_fryba: ω2
  std::vector<double> table_n;  // table: spatial frequency [cycles/m], strictly increasing, > 0
  std::vector<double> table_S;  // table: S [m²/(cycle/m)], > 0
  double gain = 1.0;            // user multiplier on S; 1 for the published spectrum
  // Wavelength range the source quotes for the formula [m] (informative; not enforced).
  double source_lambda_min_m = 0.0;
  double source_lambda_max_m = 0.0;
  std::string source;  // citation of the formula and constants
};

// S(n) in the internal convention [m²/(cycle/m)] at n > 0 [cycles/m].
// Throws InvalidInput("psd") if n lies outside a table's range (no silent extrapolation).
double evaluate(const Spectrum& s, double n_cpm);

// The one conversion rule from a one-sided density in Ω [rad/m] to the internal one:
// S(n) = 2π S_Ω(2πn). Exposed so that the conversion itself is tested.
double density_cycles_from_rad(double S_omega_m2_per_rad_per_m);

// Presets. Names: "sncf_good", "sncf_poor", "german_low", "german_high",
// "fra_v2_class1" … "fra_v2_class6", "fra_fryba_class1" … "fra_fryba_class6".
// Throws InvalidInput("psd") for an unknown name; the message lists the valid names.
Spectrum make_preset(const std::string& name);
std::vector<std::string> preset_names();

// User-tabulated PSD in the internal convention (n in cycles/m, S in m²/(cycle/m)); between nodes
// S is interpolated linearly in (log n, log S), i.e. as a power law. Validates: ≥ 2 rows, n strictly
// increasing and > 0, S > 0 and finite (InvalidInput("psd/table/<row>")).
Spectrum make_table(const std::vector<double>& n_cpm, const std::vector<double>& S_m3);

// The spatial-frequency interval [n_lo, n_hi] on which S is defined (table range; (0, ∞) otherwise).
double domain_lo(const Spectrum& s);
double domain_hi(const Spectrum& s);

}  // namespace viaduct::psd
