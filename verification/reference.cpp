#include "verification/reference.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace viaduct::verification::reference {

double beam_frequency_hz(double betaL, double L, double EI, double mu) {
  return betaL * betaL / (2 * M_PI * L * L) * std::sqrt(EI / mu);
}

namespace {
// One damped mode q̈ + 2ζωq̇ + ω²q = F sin(Wt) from rest: the particular plus the homogeneous solution.
struct ModeState {
  double q, dq;
};
ModeState forced_mode(double t, double F, double W, double wn, double z) {
  const double D = std::pow(wn * wn - W * W, 2) + std::pow(2 * z * wn * W, 2);
  const double qp = F * ((wn * wn - W * W) * std::sin(W * t) - 2 * z * wn * W * std::cos(W * t)) / D;
  const double dqp = F * W * ((wn * wn - W * W) * std::cos(W * t) + 2 * z * wn * W * std::sin(W * t)) / D;
  const double qp0 = -F * 2 * z * wn * W / D, dqp0 = F * (wn * wn - W * W) * W / D;
  const double wd = wn * std::sqrt(1 - z * z);
  const double A = -qp0, B = (z * wn * A - dqp0) / wd;
  const double e = std::exp(-z * wn * t), c = std::cos(wd * t), s = std::sin(wd * t);
  const double qh = e * (A * c + B * s);
  const double dqh = e * ((-z * wn * A + wd * B) * c + (-z * wn * B - wd * A) * s);
  return {qp + qh, dqp + dqh};
}
// Free damped vibration from (q0, dq0) after time t.
double free_mode(double t, ModeState s0, double wn, double z) {
  const double wd = wn * std::sqrt(1 - z * z);
  const double A = s0.q, B = (s0.dq + z * wn * s0.q) / wd;
  return std::exp(-z * wn * t) * (A * std::cos(wd * t) + B * std::sin(wd * t));
}
}  // namespace

double fryba_midspan_m(double t, double P, double v, double L, double EI, double mu, double ra, double rb, int n_modes) {
  const double T = L / v;
  double w = 0.0;
  for (int n = 1; n <= n_modes; ++n) {
    const double s = std::sin(n * M_PI / 2);
    if (std::abs(s) < 1e-12) continue;  // antisymmetric modes do not move mid-span
    const double wn = std::pow(n * M_PI / L, 2) * std::sqrt(EI / mu);
    const double z = ra / (2 * wn) + rb * wn / 2;
    if (z >= 0.99) continue;
    const double W = n * M_PI * v / L, F = 2 * P / (mu * L);
    const double q = t <= T ? forced_mode(t, F, W, wn, z).q : free_mode(t - T, forced_mode(T, F, W, wn, z), wn, z);
    w -= q * s;
  }
  return w;
}

double single_force_residual_amplitude_m(double P, double v, double L, double EI, double mu) {
  const double w1 = std::pow(M_PI / L, 2) * std::sqrt(EI / mu), W = M_PI * v / L, F = 2 * P / (mu * L);
  return F * 2 * W * std::abs(std::cos(w1 * L / (2 * v))) / (w1 * std::abs(w1 * w1 - W * W));
}

SprungMassResponse sprung_mass_modal_rk4(double L, double EI, double mu, double mb, double mw, double k, double c, double v,
                                         int n, double h, int keep_every) {
  // (μL/2) q̈ₙ + m_w φₙ Σ q̈ₘφₘ = −(μL/2)ωₙ² qₙ − φₙ [m_w (2v Σ q̇ₘφₘ' + v² Σ qₘφₘ'' + g) − f],
  // m_b z̈_b = −f − m_b g,  f = k (z_b − z_w) + c (ż_b − ż_w),  z_w = Σ qₙ φₙ(vt),  φₙ = sin(nπx/L).
  const double ml = mu * L / 2, g = 9.81;  // g as the engine's standard_gravity (EN 1991-2 load models)
  Eigen::VectorXd w2(n);
  for (int i = 0; i < n; ++i) w2[i] = std::pow((i + 1) * M_PI / L, 4) * EI / mu;
  auto rhs = [&](double t, const Eigen::VectorXd& y, double* body_acc) {
    const double x = v * t;
    Eigen::VectorXd phi(n), dphi(n), ddphi(n);
    for (int i = 0; i < n; ++i) {
      const double a = (i + 1) * M_PI / L;
      phi[i] = std::sin(a * x);
      dphi[i] = a * std::cos(a * x);
      ddphi[i] = -a * a * std::sin(a * x);
    }
    const Eigen::VectorXd q = y.head(n), dq = y.segment(n, n);
    const double zb = y[2 * n], dzb = y[2 * n + 1];
    const double zw = phi.dot(q), dzw = phi.dot(dq) + v * dphi.dot(q);
    const double f = k * (zb - zw) + c * (dzb - dzw);
    const double extra = mw * (2 * v * dphi.dot(dq) + v * v * ddphi.dot(q) + g) - f;
    const Eigen::MatrixXd Mq = ml * Eigen::MatrixXd::Identity(n, n) + mw * phi * phi.transpose();
    const Eigen::VectorXd r = -ml * w2.cwiseProduct(q) - phi * extra;
    Eigen::VectorXd out(2 * n + 2);
    out.head(n) = dq;
    out.segment(n, n) = Mq.ldlt().solve(r);
    out[2 * n] = dzb;
    out[2 * n + 1] = (-f - mb * g) / mb;
    if (body_acc) *body_acc = out[2 * n + 1];
    return out;
  };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(2 * n + 2);
  y[2 * n] = -mb * g / k;  // spring compressed by the body's weight, wheel on the support
  const double T = L / v;
  const int steps = static_cast<int>(std::ceil(T / h));
  const double dt = T / steps;
  SprungMassResponse out;
  for (int s = 0; s < steps; ++s) {
    const double t = s * dt;
    double acc = 0.0;
    const Eigen::VectorXd k1 = rhs(t, y, &acc);
    out.max_abs_body_a_ms2 = std::max(out.max_abs_body_a_ms2, std::abs(acc));
    const Eigen::VectorXd k2 = rhs(t + dt / 2, y + dt / 2 * k1, nullptr);
    const Eigen::VectorXd k3 = rhs(t + dt / 2, y + dt / 2 * k2, nullptr);
    const Eigen::VectorXd k4 = rhs(t + dt, y + dt * k3, nullptr);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    double mid = 0.0;
    for (int i = 0; i < n; ++i) mid += y[i] * std::sin((i + 1) * M_PI / 2);
    out.max_abs_midspan_w_m = std::max(out.max_abs_midspan_w_m, std::abs(mid));
    if (s % keep_every == 0) {
      out.t_s.push_back(t + dt);
      out.midspan_w_m.push_back(mid);
    }
  }
  return out;
}

std::vector<SectionPeak> analytic_modal_passage(double L, double EI, double mu, double zeta, int n_modes,
                                                const std::vector<AxleLoad>& axles, double v,
                                                const std::vector<double>& sections_m, double dt) {
  double last = 0.0;
  for (const auto& a : axles) last = std::max(last, a.offset_m);
  const int steps = static_cast<int>(std::ceil((L + last) / v / dt));
  const double ml = mu * L / 2;
  std::vector<double> w(n_modes), q(n_modes, 0.0), dq(n_modes, 0.0), ddq(n_modes, 0.0), keff(n_modes);
  for (int i = 0; i < n_modes; ++i) w[i] = std::pow((i + 1) * M_PI / L, 2) * std::sqrt(EI / mu);
  // Newmark average acceleration (β = ¼, γ = ½) per mode: (ω² + 2ζω·2/dt + 4/dt²) q_{n+1} = f + …
  for (int i = 0; i < n_modes; ++i) keff[i] = w[i] * w[i] + 2 * zeta * w[i] * 2 / dt + 4 / (dt * dt);
  std::vector<std::vector<double>> phi_s(sections_m.size(), std::vector<double>(n_modes));
  for (std::size_t s = 0; s < sections_m.size(); ++s)
    for (int i = 0; i < n_modes; ++i) phi_s[s][i] = std::sin((i + 1) * M_PI * sections_m[s] / L);
  auto force = [&](double t, std::vector<double>& f) {
    std::fill(f.begin(), f.end(), 0.0);
    const double x_lead = v * t;
    for (const auto& a : axles) {
      const double x = x_lead - a.offset_m;
      if (x < 0.0 || x > L) continue;
      for (int i = 0; i < n_modes; ++i) f[i] -= a.load_N * std::sin((i + 1) * M_PI * x / L) / ml;
    }
  };
  std::vector<double> f(n_modes);
  std::vector<SectionPeak> peaks(sections_m.size());
  for (int s = 1; s <= steps; ++s) {
    force(s * dt, f);
    for (int i = 0; i < n_modes; ++i) {
      const double c = 2 * zeta * w[i];
      const double rhs = f[i] + (4 / (dt * dt)) * q[i] + (4 / dt) * dq[i] + ddq[i] + c * ((2 / dt) * q[i] + dq[i]);
      const double qn = rhs / keff[i];
      const double dqn = 2 / dt * (qn - q[i]) - dq[i];
      const double ddqn = 4 / (dt * dt) * (qn - q[i]) - 4 / dt * dq[i] - ddq[i];
      q[i] = qn, dq[i] = dqn, ddq[i] = ddqn;
    }
    for (std::size_t k = 0; k < sections_m.size(); ++k) {
      double ws = 0.0, as = 0.0;
      for (int i = 0; i < n_modes; ++i) ws += q[i] * phi_s[k][i], as += ddq[i] * phi_s[k][i];
      peaks[k].max_abs_w_m = std::max(peaks[k].max_abs_w_m, std::abs(ws));
      peaks[k].max_abs_a_ms2 = std::max(peaks[k].max_abs_a_ms2, std::abs(as));
    }
  }
  return peaks;
}

double german_low_rad(double W) {
  const double Wc = 0.8246, Wr = 0.0206, A = 4.032e-7;  // seed Eq. 2; fact sheet §5.1 [V2]
  return A * Wc * Wc / ((W * W + Wr * Wr) * (W * W + Wc * Wc));
}

double german_low_band_variance_m2(double lmin, double lmax, int m) {
  const double a = 2 * M_PI / lmax, b = 2 * M_PI / lmin, h = (b - a) / m;
  double s = german_low_rad(a) + german_low_rad(b);
  for (int i = 1; i < m; ++i) s += (i % 2 ? 4.0 : 2.0) * german_low_rad(a + i * h);
  return s * h / 3.0;
}

}  // namespace viaduct::verification::reference
