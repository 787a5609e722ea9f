#include "psd/spectral.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

#include "psd/fft.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {

namespace {
// Forward transform of z into a fresh buffer.
void forward(const std::vector<double>& z, detail::ComplexBuffer& X) {
  const std::size_t N = z.size();
  detail::FftPlan plan(detail::FftPlan::Kind::r2c, N);
  detail::RealBuffer in(N);
  for (std::size_t j = 0; j < N; ++j) in.data[j] = z[j];
  plan.r2c(in.data, X.data);
}

std::vector<double> inverse(detail::ComplexBuffer& X, std::size_t N) {
  detail::FftPlan plan(detail::FftPlan::Kind::c2r, N);
  detail::RealBuffer out(N);
  plan.c2r(X.data, out.data);
  std::vector<double> r(out.data, out.data + N);
  for (double& v : r) v /= static_cast<double>(N);  // FFTW is unnormalised
  return r;
}
}  // namespace

Derivatives spectral_derivatives(const std::vector<double>& z, double dx) {
  assert(z.size() >= 2 && dx > 0.0);
  const std::size_t N = z.size(), M = N / 2 + 1;
  detail::ComplexBuffer X(M), D1(M), D2(M);
  forward(z, X);
  const double P = static_cast<double>(N) * dx;
  for (std::size_t k = 0; k < M; ++k) {
    const bool nyquist = (N % 2 == 0) && k == N / 2;
    const double w = nyquist ? 0.0 : two_pi * static_cast<double>(k) / P;
    const double re = X.data[k][0], im = X.data[k][1];
    D1.data[k][0] = -w * im;  // i·w·X
    D1.data[k][1] = w * re;
    D2.data[k][0] = -w * w * re;
    D2.data[k][1] = -w * w * im;
  }
  return {inverse(D1, N), inverse(D2, N)};
}

std::vector<double> band_filter(const std::vector<double>& z, double dx, const std::vector<Band>& bands) {
  assert(z.size() >= 2 && dx > 0.0);
  const std::size_t N = z.size(), M = N / 2 + 1;
  detail::ComplexBuffer X(M);
  forward(z, X);
  const double P = static_cast<double>(N) * dx;
  for (std::size_t k = 0; k < M; ++k) {
    const double n = static_cast<double>(k) / P;
    bool keep = k > 0 && !((N % 2 == 0) && k == N / 2);
    if (keep) {
      keep = false;
      for (const auto& b : bands) keep = keep || contains(b, n);
    }
    if (!keep) X.data[k][0] = X.data[k][1] = 0.0;
  }
  return inverse(X, N);
}

double band_sigma_sampled(const std::vector<double>& z, double dx, const Band& band) {
  const std::vector<double> f = band_filter(z, dx, {band});
  double ss = 0.0;
  for (double v : f) ss += v * v;  // mean already removed (DC bin zeroed)
  return std::sqrt(ss / static_cast<double>(f.size()));
}

}  // namespace viaduct::psd
