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
//
// The whole generalised-α family (Chung & Hulbert 1993, J. Appl. Mech. 60: 371–375) is the same
// recurrence: it balances M ü at (1 − α_m) ü' + α_m ü and C u̇ + K u at (1 − α_f) x' + α_f x,
//   M ü_{n+1−α_m} + C u̇_{n+1−α_f} + K u_{n+1−α_f} = f_{n+1−α_f}.
// Taking the α_f-point displacement s = (1 − α_f) u' + α_f u as the step's unknown keeps K on s alone
// (no K u_n product): the step matrix is K + m0 M + c1 C with m0 = (1 − α_m) c0/(1 − α_f), its
// right-hand side f_{n+1−α_f} + M w₁ + C w₂, and u' = (s − α_f u)/(1 − α_f) is recovered in the update.
// α_f = α_m = 0: Newmark; α_f = 0: Wood–Bossak–Zienkiewicz; α_m = 0: Hilber–Hughes–Taylor.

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
  // The damping's: w₂ = c1 u + d4 u̇ + d5 ü ((d4, d5) = (c4, c5) unless α_f > 0).
  double d4, d5;
  // α_f: the stiffness, damping and load balanced at (1 − α_f) x' + α_f x; the step solves for
  // s = (1 − α_f) u' + α_f u, and u' = ku[0] s + ku[1] u (1 and 0 for α_f = 0: u' = s, exactly).
  double alpha_f = 0.0;
  double ku[2];
  // w₁' = k[0] s + k[1] u + k[2] w₁ + k[3] w₂;  w₂' = k[4] s + k[5] u + k[6] w₁ + k[7] w₂.
  double k[8];
  // u̇ = (d5 d₁ − m3 d₂)/det, ü = (m2 d₂ − d4 d₁)/det with d₁ = w₁ − m0 u, d₂ = w₂ − c1 u.
  double inv_det;

  NewmarkRecurrence(double dt, double beta, double gamma, double alpha_inertia = 0.0, double alpha_stiffness = 0.0) {
    if (!(dt > 0)) throw std::invalid_argument("Newmark: dt must be > 0");
    if (!(beta > 0) || !(gamma > 0)) throw std::invalid_argument("Newmark: beta and gamma must be > 0");
    // Chung & Hulbert 1993: unconditionally stable for α_m ≤ α_f ≤ ½ (with γ = ½ − α_m + α_f, β ≥ γ/2).
    if (!(alpha_stiffness >= 0 && alpha_stiffness <= 0.5)) throw std::invalid_argument("Newmark: alpha_f must be in [0, 1/2]");
    if (!(alpha_inertia <= alpha_stiffness && alpha_inertia > -1))
      throw std::invalid_argument("Newmark: alpha_m must be in (-1, alpha_f]");
    dt_s = dt;
    c0 = 1.0 / (beta * dt * dt);
    c1 = gamma / (beta * dt);
    c2 = 1.0 / (beta * dt);
    c3 = 1.0 / (2.0 * beta) - 1.0;
    c4 = gamma / beta - 1.0;
    c5 = dt / 2.0 * (gamma / beta - 2.0);
    c6 = dt * (1.0 - gamma);
    c7 = gamma * dt;
    alpha_m = alpha_inertia;
    alpha_f = alpha_stiffness;
    if (alpha_f == 0.0) newmark_or_bossak(beta);
    else generalised_alpha(beta);
  }

  // The textbook form, for a state kept as (u, u̇, ü) (the vehicles' few DOFs): given u' and u,
  // ü' = c0 (u' − u) − c2 u̇ − c3 ü and u̇' = u̇ + c6 ü + c7 ü' replace v and a.
  void advance(double u_new, double u, double& v, double& a) const {
    const double a_new = c0 * (u_new - u) - c2 * v - c3 * a;
    v += c6 * a + c7 * a_new;
    a = a_new;
  }
  double w1(double u, double v, double a) const { return m0 * u + m2 * v + m3 * a; }
  double w2(double u, double v, double a) const { return c1 * u + d4 * v + d5 * a; }
  double velocity(double u, double w1, double w2) const { return (d5 * (w1 - m0 * u) - m3 * (w2 - c1 * u)) * inv_det; }
  double acceleration(double u, double w1, double w2) const { return (m2 * (w2 - c1 * u) - d4 * (w1 - m0 * u)) * inv_det; }
  // The displacement at t_{n+1} from the step's solution s and the old u (s itself for α_f = 0).
  double displacement(double s, double u) const { return alpha_f == 0.0 ? s : ku[0] * s + ku[1] * u; }

 private:
  // α_f = 0: the constants as they have always been computed (results bit for bit).
  void newmark_or_bossak(double beta) {
    const bool plain = alpha_m == 0.0;  // plain Newmark keeps its exact arithmetic (results bit for bit)
    m0 = plain ? c0 : (1 - alpha_m) * c0;
    m2 = plain ? c2 : (1 - alpha_m) * c2;
    m3 = plain ? c3 : (1 - alpha_m) * c3 - alpha_m;
    d4 = c4;
    d5 = c5;
    ku[0] = 1.0;
    ku[1] = 0.0;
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

  // α_f > 0. With g = 1/(1 − α_f): u' − u = g (s − u), so
  //   (1 − α_m) ü' + α_m ü = m0 s − w₁,  m0 = (1 − α_m) c0 g,  m2 = (1 − α_m) c2,  m3 = (1 − α_m) c3 − α_m;
  //   (1 − α_f) u̇' + α_f u̇ = c1 s − w₂,  d4 = (1 − α_f) c7 c2 − 1,  d5 = (1 − α_f)(c7 c3 − c6)
  // (c7 c0 = c1; α_f = 0 gives d4 = c4, d5 = c5). Each of u', u̇', ü' is linear in (s, u, w₁, w₂): the
  // coefficients below are carried as 4-vectors over (s, u, w₁, w₂).
  void generalised_alpha(double beta) {
    const double g = 1.0 / (1.0 - alpha_f);
    m0 = (1 - alpha_m) * c0 * g;
    m2 = (1 - alpha_m) * c2;
    m3 = (1 - alpha_m) * c3 - alpha_m;
    d4 = (1 - alpha_f) * c7 * c2 - 1.0;
    d5 = (1 - alpha_f) * (c7 * c3 - c6);
    const double det = m2 * d5 - m3 * d4;
    if (!(std::abs(det * beta) > 1e-9))
      throw std::invalid_argument("Newmark: these beta, gamma and alpha leave the velocity undetermined");
    inv_det = 1.0 / det;
    // u̇ = velocity(u, w₁, w₂), ü = acceleration(u, w₁, w₂) as 4-vectors over (s, u, w₁, w₂).
    const double v[4] = {0.0, -(d5 * m0 - m3 * c1) * inv_det, d5 * inv_det, -m3 * inv_det};
    const double a[4] = {0.0, -(m2 * c1 - d4 * m0) * inv_det, -d4 * inv_det, m2 * inv_det};
    const double u1[4] = {g, -alpha_f * g, 0.0, 0.0}, u0[4] = {0.0, 1.0, 0.0, 0.0};
    ku[0] = u1[0];
    ku[1] = u1[1];
    double a1[4], v1[4];
    for (int i = 0; i < 4; ++i) {
      a1[i] = c0 * (u1[i] - u0[i]) - c2 * v[i] - c3 * a[i];  // Newmark: ü' = c0 (u' − u) − c2 u̇ − c3 ü
      v1[i] = v[i] + c6 * a[i] + c7 * a1[i];                 //          u̇' = u̇ + c6 ü + c7 ü'
      k[i] = m0 * u1[i] + m2 * v1[i] + m3 * a1[i];
      k[4 + i] = c1 * u1[i] + d4 * v1[i] + d5 * a1[i];
    }
  }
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
