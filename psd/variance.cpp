#include "psd/variance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "psd/errors.hpp"

namespace viaduct::psd {

namespace {

// Gauss–Kronrod 7/15 nodes and weights on [-1, 1] (standard tabulation, e.g. QUADPACK qk15).
constexpr double xgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                           0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                           0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                           0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr double wgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                           0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                           0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                           0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                          0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Piece {
  double value, error;
};

template <class F>
Piece gk15(const F& f, double a, double b) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = fc * wgk[7], g = fc * wg[3];
  for (int j = 0; j < 7; ++j) {
    const double f1 = f(c - h * xgk[j]), f2 = f(c + h * xgk[j]);
    k += wgk[j] * (f1 + f2);
    if (j % 2 == 1) g += wg[j / 2] * (f1 + f2);
  }
  return {k * h, std::abs((k - g) * h)};
}

template <class F>
double adaptive(const F& f, double a, double b, double rel_tol, double abs_floor, int depth) {
  const Piece whole = gk15(f, a, b);
  if (depth >= 50 || whole.error <= std::max(rel_tol * std::abs(whole.value), abs_floor)) return whole.value;
  const double m = 0.5 * (a + b);
  return adaptive(f, a, m, rel_tol, 0.5 * abs_floor, depth + 1) + adaptive(f, m, b, rel_tol, 0.5 * abs_floor, depth + 1);
}

double log_space_integral(const Spectrum& s, double lo, double hi, double rel_tol) {
  auto f = [&s](double u) {
    const double n = std::exp(u);
    return evaluate(s, n) * n;
  };
  const double a = std::log(lo), b = std::log(hi);
  // Absolute floor from a first coarse estimate, so that a tiny sub-interval does not recurse forever.
  const double coarse = std::abs(gk15(f, a, b).value);
  return adaptive(f, a, b, rel_tol, rel_tol * coarse * 1e-3, 0);
}

}  // namespace

double band_variance(const Spectrum& s, double lo, double hi, double rel_tol) {
  assert(lo > 0.0 && hi >= lo);
  if (hi == lo) return 0.0;
  if (lo < domain_lo(s) || hi > domain_hi(s))
    throw InvalidInput("psd", "band [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                  "] cycles/m lies outside the table range [" + std::to_string(domain_lo(s)) + ", " +
                                  std::to_string(domain_hi(s)) + "]: extend the table");
  if (s.form != Form::table) return log_space_integral(s, lo, hi, rel_tol);
  double total = 0.0, a = lo;
  for (double node : s.table_n) {
    if (node <= a) continue;
    const double b = std::min(node, hi);
    total += log_space_integral(s, a, b, rel_tol);
    a = b;
    if (a >= hi) break;
  }
  if (a < hi) total += log_space_integral(s, a, hi, rel_tol);
  return total;
}

double variance(const Spectrum& s, const Band& band) { return band_variance(s, n_lo(band), n_hi(band)); }

double variance(const Spectrum& s, const std::vector<Band>& bands) {
  double v = 0.0;
  for (const auto& b : bands) v += variance(s, b);
  return v;
}

double sigma(const Spectrum& s, const Band& band) { return std::sqrt(variance(s, band)); }

}  // namespace viaduct::psd
