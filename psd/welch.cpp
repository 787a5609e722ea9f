#include "psd/welch.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "psd/fft.hpp"

namespace viaduct::psd {

WelchEstimate welch(const std::vector<double>& z, double dx, std::size_t M, double overlap) {
  if (M < 4 || M % 2 != 0 || M > z.size())
    throw std::invalid_argument("welch: segment length must be even, >= 4 and <= the record length");
  if (!(overlap >= 0.0 && overlap < 1.0)) throw std::invalid_argument("welch: overlap must be in [0, 1)");
  if (!(dx > 0.0)) throw std::invalid_argument("welch: dx must be > 0");
  const std::size_t step =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround((1.0 - overlap) * static_cast<double>(M))));
  std::vector<double> w(M);
  double sw2 = 0.0;
  for (std::size_t j = 0; j < M; ++j) {
    const double s = std::sin(std::numbers::pi * static_cast<double>(j) / static_cast<double>(M));
    w[j] = s * s;
    sw2 += w[j] * w[j];
  }
  const std::size_t K = M / 2 + 1;
  WelchEstimate e;
  e.dn_cpm = 1.0 / (static_cast<double>(M) * dx);
  e.n_cpm.resize(K);
  e.S_m3.assign(K, 0.0);
  for (std::size_t k = 0; k < K; ++k) e.n_cpm[k] = static_cast<double>(k) * e.dn_cpm;
  detail::FftPlan plan(detail::FftPlan::Kind::r2c, M);
  detail::RealBuffer in(M);
  detail::ComplexBuffer X(K);
  for (std::size_t start = 0; start + M <= z.size(); start += step) {
    double mean = 0.0;
    for (std::size_t j = 0; j < M; ++j) mean += z[start + j];
    mean /= static_cast<double>(M);
    for (std::size_t j = 0; j < M; ++j) in.data[j] = w[j] * (z[start + j] - mean);
    plan.r2c(in.data, X.data);
    for (std::size_t k = 0; k < K; ++k) {
      const double c = (k == 0 || k == M / 2) ? 1.0 : 2.0;
      e.S_m3[k] += c * (X.data[k][0] * X.data[k][0] + X.data[k][1] * X.data[k][1]) * dx / sw2;
    }
    ++e.n_segments;
  }
  for (double& s : e.S_m3) s /= static_cast<double>(e.n_segments);
  return e;
}

}  // namespace viaduct::psd
