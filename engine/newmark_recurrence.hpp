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
#include <stdexcept>

namespace viaduct {

struct NewmarkRecurrence {
  double c0, c1, c2, c3, c4, c5, c6, c7;
  // w₁' = k[0] u' + k[1] u + k[2] w₁ + k[3] w₂;  w₂' = k[4] u' + k[5] u + k[6] w₁ + k[7] w₂.
  double k[8];
  // u̇ = (c5 d₁ − c3 d₂)/det, ü = (c2 d₂ − c4 d₁)/det with d₁ = w₁ − c0 u, d₂ = w₂ − c1 u.
  double inv_det;

  NewmarkRecurrence(double dt, double beta, double gamma) {
    if (!(dt > 0)) throw std::invalid_argument("Newmark: dt must be > 0");
    if (!(beta > 0) || !(gamma > 0)) throw std::invalid_argument("Newmark: beta and gamma must be > 0");
    c0 = 1.0 / (beta * dt * dt);
    c1 = gamma / (beta * dt);
    c2 = 1.0 / (beta * dt);
    c3 = 1.0 / (2.0 * beta) - 1.0;
    c4 = gamma / beta - 1.0;
    c5 = dt / 2.0 * (gamma / beta - 2.0);
    c6 = dt * (1.0 - gamma);
    c7 = gamma * dt;
    const double det = c2 * c5 - c3 * c4;
    if (!(std::abs(det * beta) > 1e-9))
      throw std::invalid_argument("Newmark: beta = gamma - 1/2 (gamma >= 1) leaves the velocity undetermined");
    inv_det = 1.0 / det;
    // u̇ + c6 ü = e1 d₁ + e2 d₂, so u̇' = c7 c0 u' − (e1 c0 + e2 c1) u + (e1 − c7) w₁ + e2 w₂ and ü' = c0 u' − w₁.
    const double e1 = (c5 - c6 * c4) * inv_det, e2 = (c6 * c2 - c3) * inv_det;
    const double vu1 = c7 * c0, vu = -(e1 * c0 + e2 * c1), vw1 = e1 - c7, vw2 = e2;
    k[0] = c0 + c2 * vu1 + c3 * c0;
    k[1] = c2 * vu;
    k[2] = c2 * vw1 - c3;
    k[3] = c2 * vw2;
    k[4] = c1 + c4 * vu1 + c5 * c0;
    k[5] = c4 * vu;
    k[6] = c4 * vw1 - c5;
    k[7] = c4 * vw2;
  }

  double w1(double u, double v, double a) const { return c0 * u + c2 * v + c3 * a; }
  double w2(double u, double v, double a) const { return c1 * u + c4 * v + c5 * a; }
  double velocity(double u, double w1, double w2) const {
    return (c5 * (w1 - c0 * u) - c3 * (w2 - c1 * u)) * inv_det;
  }
  double acceleration(double u, double w1, double w2) const {
    return (c2 * (w2 - c1 * u) - c4 * (w1 - c0 * u)) * inv_det;
  }
};

// A state stored as (u, w₁, w₂), read as displacement, velocity and acceleration by DOF: each of the
// three members has operator[] so that DofCombination::evaluate reads it like a vector.
struct NewmarkStateView {
  const double* u;
  const double* w1;
  const double* w2;
  const NewmarkRecurrence* r;

  struct Velocity {
    const NewmarkStateView* s;
    double operator[](int p) const { return s->r->velocity(s->u[p], s->w1[p], s->w2[p]); }
  };
  struct Acceleration {
    const NewmarkStateView* s;
    double operator[](int p) const { return s->r->acceleration(s->u[p], s->w1[p], s->w2[p]); }
  };
  Velocity velocity() const { return {this}; }
  Acceleration acceleration() const { return {this}; }
};

}  // namespace viaduct
