#pragma once
// Newmark-β (seed §2.6) as a recurrence on three vectors instead of five. A step solves
//   (K + c0 M + c1 C) u' = f' + M w₁ + C w₂,   w₁ = c0 u + c2 u̇ + c3 ü,   w₂ = c1 u + c4 u̇ + c5 ü
// (Bathe's a0 … a7 as c0 … c7), and then needs u', the next w₁ and w₂ — nothing else. Since
// ü' = c0 (u' − u) − c2 u̇ − c3 ü = c0 u' − w₁ and (u̇, ü) follow from (u, w₁, w₂) by the 2 × 2 system
//   [c2 c3; c4 c5] [u̇; ü] = [w₁ − c0 u; w₂ − c1 u],   det = c2 c5 − c3 c4 = (2γ − 1 − 2β)/(2β),
// the next w₁, w₂ are linear in (u', u, w₁, w₂) with eight constants: a DOF's update is 14 flops on
// three numbers, where the textbook form (u, u̇, ü, w₁, w₂) reads and writes five. For the trapezoidal
// rule (β = ¼, γ = ½) u drops out: w₂' = 2c1 u' − w₂, w₁' = 16/dt² u' − c2 w₂ − w₁.
// u̇ and ü are recovered where they are read (deck sections, wheels). det = 0 only for β = γ − ½,
// which with the stability bound 2β ≥ γ needs γ ≥ 1; the constructor refuses it.

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace viaduct {

struct NewmarkRecurrence {
  // Bathe's constants of the Newmark rule: ü' = c0 (u' − u) − c2 u̇ − c3 ü, u̇' = u̇ + c6 ü + c7 ü'.
  double c0, c1, c2, c3, c4, c5, c6, c7;
  double dt_s;  // the step
  // The inertia's constants: w₁ = m0 u + m2 u̇ + m3 ü, and the step matrix is K + m0 M + c1 C. Plain
  // Newmark: (m0, m2, m3) = (c0, c2, c3). The Wood–Bossak–Zienkiewicz α-method (alpha_m < 0) balances
  // the inertia at (1 − α_m) ü' + α_m ü (Wood, Bossak & Zienkiewicz 1980, Int. J. Numer. Meth. Eng. 15:
  // 1562–1566): m0 = (1 − α_m) c0, m2 = (1 − α_m) c2, m3 = (1 − α_m) c3 − α_m. With γ = ½ − α_m and
  // β = (1 − α_m)²/4 it is second-order accurate and damps only near the Nyquist frequency
  // (spectral radius ρ∞ = (1 + α_m)/(1 − α_m) as ω dt → ∞).
  double alpha_m = 0.0, m0, m2, m3;
  // w₁' = k[0] u' + k[1] u + k[2] w₁ + k[3] w₂;  w₂' = k[4] u' + k[5] u + k[6] w₁ + k[7] w₂.
  double k[8];
  // u̇ = (c5 d₁ − m3 d₂)/det, ü = (m2 d₂ − c4 d₁)/det with d₁ = w₁ − m0 u, d₂ = w₂ − c1 u.
  double inv_det;

  NewmarkRecurrence(double dt, double beta, double gamma, double alpha_bossak = 0.0) {
    if (!(dt > 0)) throw std::invalid_argument("Newmark: dt must be > 0");
    if (!(beta > 0) || !(gamma > 0)) throw std::invalid_argument("Newmark: beta and gamma must be > 0");
    if (!(alpha_bossak <= 0 && alpha_bossak > -1)) throw std::invalid_argument("Newmark: alpha_m must be in (-1, 0]");
    dt_s = dt;
    c0 = 1.0 / (beta * dt * dt);
    c1 = gamma / (beta * dt);
    c2 = 1.0 / (beta * dt);
    c3 = 1.0 / (2.0 * beta) - 1.0;
    c4 = gamma / beta - 1.0;
    c5 = dt / 2.0 * (gamma / beta - 2.0);
    c6 = dt * (1.0 - gamma);
    c7 = gamma * dt;
    alpha_m = alpha_bossak;
    const bool plain = alpha_m == 0.0;  // plain Newmark keeps its exact arithmetic (results bit for bit)
    m0 = plain ? c0 : (1 - alpha_m) * c0;
    m2 = plain ? c2 : (1 - alpha_m) * c2;
    m3 = plain ? c3 : (1 - alpha_m) * c3 - alpha_m;
    const double det = m2 * c5 - m3 * c4;
    if (!(std::abs(det * beta) > 1e-9))
      throw std::invalid_argument("Newmark: beta = gamma - 1/2 (gamma >= 1) leaves the velocity undetermined");
    inv_det = 1.0 / det;
    // c2 u̇ + c3 ü = f1 d₁ + f2 d₂ (f1 = 1, f2 = 0 for plain Newmark), so
    // ü' = c0 u' + (f1 m0 + f2 c1 − c0) u − f1 w₁ − f2 w₂;  u̇ + c6 ü = e1 d₁ + e2 d₂, u̇' = that + c7 ü'.
    const double f1 = plain ? 1.0 : (c2 * c5 - c3 * c4) * inv_det, f2 = plain ? 0.0 : (c3 * m2 - c2 * m3) * inv_det;
    const double e1 = (c5 - c6 * c4) * inv_det, e2 = (c6 * m2 - m3) * inv_det;
    const double au1 = c0, au = plain ? 0.0 : f1 * m0 + f2 * c1 - c0, aw1 = -f1, aw2 = -f2;
    const double vu1 = c7 * au1, vu = -(e1 * m0 + e2 * c1) + c7 * au, vw1 = e1 + c7 * aw1, vw2 = e2 + c7 * aw2;
    k[0] = m0 + m2 * vu1 + m3 * au1;
    k[1] = m2 * vu + m3 * au;
    k[2] = m2 * vw1 + m3 * aw1;
    k[3] = m2 * vw2 + m3 * aw2;
    k[4] = c1 + c4 * vu1 + c5 * au1;
    k[5] = c4 * vu + c5 * au;
    k[6] = c4 * vw1 + c5 * aw1;
    k[7] = c4 * vw2 + c5 * aw2;
  }

  // The textbook form, for a state kept as (u, u̇, ü) (the vehicles' few DOFs): given u' and u,
  // ü' = c0 (u' − u) − c2 u̇ − c3 ü and u̇' = u̇ + c6 ü + c7 ü' replace v and a.
  void advance(double u_new, double u, double& v, double& a) const {
    const double a_new = c0 * (u_new - u) - c2 * v - c3 * a;
    v += c6 * a + c7 * a_new;
    a = a_new;
  }
  double w1(double u, double v, double a) const { return m0 * u + m2 * v + m3 * a; }
  double w2(double u, double v, double a) const { return c1 * u + c4 * v + c5 * a; }
  double velocity(double u, double w1, double w2) const { return (c5 * (w1 - m0 * u) - m3 * (w2 - c1 * u)) * inv_det; }
  double acceleration(double u, double w1, double w2) const { return (m2 * (w2 - c1 * u) - c4 * (w1 - m0 * u)) * inv_det; }
};

// A state stored as (u, w₁, w₂), read as displacement, velocity and acceleration by DOF: each of the
// readers has operator[] so that DofCombination::evaluate reads it like a vector. stride > 1: one column
// of k interleaved states (entry p at [p · stride], issue 20's blocks).
struct NewmarkStateView {
  const double* u;
  const double* w1;
  const double* w2;
  const NewmarkRecurrence* r;
  int stride = 1;

  struct Strided {
    const double* x;
    int stride;
    double operator[](int p) const { return x[static_cast<std::ptrdiff_t>(p) * stride]; }
  };
  struct Velocity {
    const NewmarkStateView* s;
    double operator[](int p) const {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(p) * s->stride;
      return s->r->velocity(s->u[i], s->w1[i], s->w2[i]);
    }
  };
  struct Acceleration {
    const NewmarkStateView* s;
    double operator[](int p) const {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(p) * s->stride;
      return s->r->acceleration(s->u[i], s->w1[i], s->w2[i]);
    }
  };
  Strided displacement() const { return {u, stride}; }
  Strided w1_state() const { return {w1, stride}; }
  Strided w2_state() const { return {w2, stride}; }
  Velocity velocity() const { return {this}; }
  Acceleration acceleration() const { return {this}; }
};

}  // namespace viaduct
