// A deck with torsion and several tracks (issue 40): the twist DOF (Saint-Venant, linear, fork supports)
// against closed forms — torsional frequencies f_k = (k/2L)·√(GJ/I_p), an eccentric moving force against a
// modal series of bending and torsional modes written here, the static twist under an eccentric LM71
// against a hand calculation — and a planar deck's matrices unchanged (golden hashes recorded before the
// twist DOF existed).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "model_file/model_json.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

// A 20 m simply supported deck with torsion: GJ, I_p of a box girder (first torsional frequency near the
// second bending one), one track at e.
constexpr double L = 20.0, EI = 8e10, mu = 14000.0, GJ = 6e10, Ip = 1.2e5, e = 2.35;

BridgeInput torsion_deck(double element_m, double zeta = 0.0) {
  BridgeInput b = test::simply_supported(L, EI, mu, element_m, zeta);
  b.GJ_Nm2 = {GJ};
  b.torsional_inertia_kgm2_per_m = {Ip};
  b.track_eccentricity_m = {e};
  return b;
}

double torsion_hz(int k) { return k / (2 * L) * std::sqrt(GJ / Ip); }
double bending_hz(int n) { return n * n * M_PI / (2 * L * L) * std::sqrt(EI / mu); }

// One mode q̈ + 2ζωq̇ + ω²q = F sin(Wt), at rest at t = 0: (q, q̇, q̈) in closed form (particular +
// homogeneous solution), for ζ < 1.
struct ModeState {
  double q, dq, ddq;
};
ModeState forced_mode(double t, double F, double W, double w, double z) {
  const double D = std::pow(w * w - W * W, 2) + std::pow(2 * z * w * W, 2);
  const double a = F * (w * w - W * W) / D, b = -F * 2 * z * w * W / D;  // q_p = a sin Wt + b cos Wt
  const double wd = w * std::sqrt(1 - z * z);
  const double A = -b, B = (z * w * A - a * W) / wd;  // q(0) = 0, q̇(0) = 0
  const double ex = std::exp(-z * w * t), c = std::cos(wd * t), s = std::sin(wd * t);
  const double q = a * std::sin(W * t) + b * std::cos(W * t) + ex * (A * c + B * s);
  const double dq =
      a * W * std::cos(W * t) - b * W * std::sin(W * t) + ex * ((-z * w * A + wd * B) * c + (-z * w * B - wd * A) * s);
  return {q, dq, F * std::sin(W * t) - 2 * z * w * dq - w * w * q};
}

// A mode after the force has left at T: free damped vibration from its state at T.
ModeState mode_at(double t, double T, double F, double W, double w, double z) {
  if (t <= T) return forced_mode(t, F, W, w, z);
  const ModeState s = forced_mode(T, F, W, w, z);
  const double wd = w * std::sqrt(1 - z * z), tau = t - T, ex = std::exp(-z * w * tau);
  const double A = s.q, B = (s.dq + z * w * s.q) / wd, c = std::cos(wd * tau), sn = std::sin(wd * tau);
  const double q = ex * (A * c + B * sn), dq = ex * ((-z * w * A + wd * B) * c + (-z * w * B - wd * A) * sn);
  return {q, dq, -2 * z * w * dq - w * w * q};
}

// The deck's vertical displacement, velocity and acceleration under the loaded track, w + e·θ at x, as a
// force P (downward) crosses it on that track at v (t from its entry at x = 0, free vibration after it left):
// the bending series w = −Σ qₙ sin(nπx/L), (2P/μL) sin(nπvt/L) driving qₙ, and the torsional one
// θ = −Σ r_k sin(kπx/L), (2Pe/I_pL) sin(kπvt/L) driving r_k; each mode's ζ from the Rayleigh law
// α/2ω + βω/2 that damps both.
ModeState eccentric_force_series(double t, double x, double P, double v, double alpha_r, double beta_r, int n_modes,
                                 double ecc = e) {
  ModeState out{0.0, 0.0, 0.0};
  const double T = L / v;
  auto add = [&](const ModeState& m, double factor) {
    out.q -= factor * m.q, out.dq -= factor * m.dq, out.ddq -= factor * m.ddq;
  };
  for (int n = 1; n <= n_modes; ++n) {
    const double shape = std::sin(n * M_PI * x / L), W = n * M_PI * v / L;
    const double wb = std::pow(n * M_PI / L, 2) * std::sqrt(EI / mu), wt = n * M_PI / L * std::sqrt(GJ / Ip);
    const double zb = alpha_r / (2 * wb) + beta_r * wb / 2, zt = alpha_r / (2 * wt) + beta_r * wt / 2;
    // Over-damped high modes are left out: their share of the displacement is below 1e-4 (n⁻⁴, n⁻²).
    if (zb < 0.99) add(mode_at(t, T, 2 * P / (mu * L), W, wb, zb), shape);
    if (zt < 0.99) add(mode_at(t, T, 2 * P * ecc / (Ip * L), W, wt, zt), ecc * shape);
  }
  return out;
}

std::uint64_t matrix_hash(const SparseMatrix& m) {  // FNV-1a over (row, column, value bits)
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  };
  for (int c = 0; c < m.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(m, c); it; ++it) {
      const long r = it.row(), cc = it.col();
      const double v = it.value();
      mix(&r, sizeof r), mix(&cc, sizeof cc), mix(&v, sizeof v);
    }
  return h;
}

}  // namespace

TEST_CASE("A deck without torsion inputs has the DOFs and the matrices of before, bit for bit", "[engine][torsion]") {
  // The hashes of M, K and C recorded with the build before issue 40 (f02f425) on the same models: any
  // change to a planar deck's assembly (a twist DOF, a reordered term) changes them.
  struct Golden {
    const char* file;
    int dofs;
    std::uint64_t M, K, C;
  };
  for (const Golden& g :
       {Golden{"skidtrask_ice2_moving_forces.json", 1400, 0xf2dbd53b1bb98fbaull, 0xb0f7398343312c17ull, 0xd892fab25001ce23ull},
        Golden{"skidtrask_bare_bridge.json", 120, 0x11765da1b9a2084eull, 0x6d731716745971a3ull, 0xc34541424ebbd890ull},
        Golden{"viaduct_three_decks.json", 2109, 0x6063ce3908915837ull, 0xb53450e104235d24ull, 0x7fbf8667ea4a7697ull},
        Golden{"two_span_elastic_bearings.json", 201, 0xea323994da94c25aull, 0x0abd66d09ee44aceull, 0x05553fdcc3a44c5eull}}) {
    INFO(g.file);
    const std::string path = std::string(VIADUCT_SOURCE_DIR) + "/examples/" + g.file;
    const PassageInput in = parse_model(read_json_file(path), std::string(VIADUCT_SOURCE_DIR) + "/examples");
    const StructureModel s = StructureModel::build(in.bridge, in.track);
    CHECK_FALSE(s.bridge_beam().has_twist());
    CHECK(s.n_dofs() == g.dofs);
    CHECK(matrix_hash(s.mass()) == g.M);
    CHECK(matrix_hash(s.stiffness()) == g.K);
    CHECK(matrix_hash(s.damping()) == g.C);
  }
}

TEST_CASE("The twist DOF: one per node, restrained at the fork supports, Saint-Venant element matrices", "[engine][torsion]") {
  const StructureModel planar = StructureModel::build(test::simply_supported(L, EI, mu, 1.0), std::nullopt);
  const StructureModel twisted = StructureModel::build(torsion_deck(1.0), std::nullopt);
  CHECK(twisted.n_dofs() == planar.n_dofs() + 21 - 2);  // 21 nodes, twist restrained at both supports
  CHECK(twisted.bridge_beam().twist_dof.front() == -1);
  CHECK(twisted.bridge_beam().twist_dof.back() == -1);
  const TorsionMatrix k = torsion_element_stiffness(GJ, 0.5), m = torsion_element_consistent_mass(Ip, 0.5);
  CHECK(k[0] == GJ / 0.5);
  CHECK(k[1] == -GJ / 0.5);
  CHECK(m[0] == Approx(Ip * 0.5 / 3));
  CHECK(m[1] == Approx(Ip * 0.5 / 6));
  // The twist mass over the free DOFs: I_p·L less, in each end element, the 2/3 of I_p·h held by the
  // restrained support node (the element's [2 1; 1 2]·I_p h/6 keeps only its free corner, I_p h/3).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(twisted.n_dofs());
  CHECK(ones.dot(twisted.deck_twist_mass() * ones) == Approx(Ip * (L - 4.0 / 3.0 * 1.0)));
}

TEST_CASE("Torsional frequencies of a simply supported deck converge to (k/2L)·√(GJ/I_p), bending ones unchanged",
          "[engine][torsion][modes]") {
  double previous_error = 1.0;
  for (double h : {2.0, 1.0, 0.5, 0.25}) {
    const StructureModel m = StructureModel::build(torsion_deck(h), std::nullopt);
    const ModalResult r = compute_modes(m.stiffness(), m.mass(), 8);
    std::vector<double> torsional, bending;
    for (int k = 0; k < 8; ++k) {
      const Eigen::VectorXd phi = r.shapes.col(k);
      (phi.dot(m.deck_twist_mass() * phi) > 0.5 ? torsional : bending).push_back(r.frequencies_hz[k]);
    }
    REQUIRE(torsional.size() >= 3);
    REQUIRE(bending.size() >= 2);
    double worst = 0.0;
    for (int k = 1; k <= 3; ++k) {
      worst = std::max(worst, std::abs(torsional[k - 1] / torsion_hz(k) - 1));
      // On a uniform mesh the sine modes are the discrete ones too: linear elements with a consistent mass
      // give ω_h² = (6/h²)(GJ/I_p)(1 − cos κ)/(2 + cos κ), κ = kπh/L, from above as (κ²/24)·ω².
      const double kappa = k * M_PI * h / L;
      const double discrete_hz = std::sqrt(6 / (h * h) * GJ / Ip * (1 - std::cos(kappa)) / (2 + std::cos(kappa))) / (2 * M_PI);
      CHECK(torsional[k - 1] == Approx(discrete_hz).epsilon(1e-8));
      CHECK(torsional[k - 1] > torsion_hz(k));
    }
    INFO("element " << h << " m: worst relative error of f_T1..3 = " << worst);
    CHECK(worst < previous_error / 3.5);  // h² convergence: a halved element, a quarter of the error
    previous_error = worst;
    if (h <= 0.5) CHECK(worst < 0.005);
    // The bare deck's bending and torsion uncouple: its bending modes are the planar deck's on the same mesh.
    const StructureModel planar = StructureModel::build(test::simply_supported(L, EI, mu, h), std::nullopt);
    const ModalResult rp = compute_modes(planar.stiffness(), planar.mass(), 2);
    CHECK(bending[0] == Approx(rp.frequencies_hz[0]).epsilon(1e-7));  // the eigensolvers' tolerance
    CHECK(bending[1] == Approx(rp.frequencies_hz[1]).epsilon(1e-7));
    CHECK(bending[0] == Approx(bending_hz(1)).epsilon(1e-5));
  }
}

TEST_CASE("An eccentric moving force follows the modal series of bending and torsional modes under the loaded track",
          "[engine][torsion][moving_force]") {
  // Displacement and velocity here (their series converge as n⁻⁴, n⁻²); the acceleration, whose raw series
  // converges as n⁻¹, band-limited as the EN check reads it in `viaduct verify` torsion.eccentric_moving_force.
  for (double zeta : {0.01, 0.02}) {
    PassageInput in;
    in.bridge = torsion_deck(L / 40, zeta);
    const double P = 2e5;
    in.axles = {{0.0, P}};
    in.speed_m_per_s = 0.25 * 2 * torsion_hz(1) * L;  // α = v/(2 f_T1 L) = 0.25 of the first torsional mode
    in.solver.dt_s = 1.0 / (torsion_hz(3) * 400);
    in.solver.free_vibration_s = 0.2;
    in.outputs.sections_m = {L / 2, L / 4};
    const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
    const PassageResult r = run_moving_force_passage(m, in);
    const auto& hst = r.history;
    const std::size_t nc = hst.columns.size();
    for (int s = 0; s < 2; ++s) {
      const double x = in.outputs.sections_m[static_cast<std::size_t>(s)];
      double fe_w = 0, ref_w = 0, fe_v = 0, ref_v = 0, worst_w = 0, planar_v = 0;
      for (std::size_t row = 0; row < hst.n_rows(); ++row) {
        const double t = hst.values[row * nc];
        const ModeState ref =
            eccentric_force_series(t, x, P, in.speed_m_per_s, m.rayleigh().alpha_per_s, m.rayleigh().beta_s, 199);
        const double w = hst.values[row * nc + 1 + 4 * s], v = hst.values[row * nc + 2 + 4 * s];
        fe_w = std::max(fe_w, std::abs(w)), ref_w = std::max(ref_w, std::abs(ref.q));
        fe_v = std::max(fe_v, std::abs(v)), ref_v = std::max(ref_v, std::abs(ref.dq));
        worst_w = std::max(worst_w, std::abs(w - ref.q));
        const ModeState planar =
            eccentric_force_series(t, x, P, in.speed_m_per_s, m.rayleigh().alpha_per_s, m.rayleigh().beta_s, 199, 0.0);
        planar_v = std::max(planar_v, std::abs(planar.dq));
      }
      INFO("zeta " << zeta << ", x = " << x << ": peak |w| " << fe_w << " vs " << ref_w << ", peak |v| " << fe_v << " vs "
                   << ref_v);
      CHECK(fe_w == Approx(ref_w).epsilon(0.01));
      CHECK(worst_w < 0.01 * ref_w);  // the whole history, free vibration included
      CHECK(fe_v == Approx(ref_v).epsilon(0.01));
      CHECK(std::abs(planar_v / ref_v - 1) > 0.1);  // the twist's share: the deck's axis alone is far off
    }
  }
}

TEST_CASE("The deck's twist over 3 m under an eccentric LM71 matches the hand calculation with fork supports",
          "[engine][torsion][static]") {
  // Fork supports: θ(0) = θ(L) = 0; a torque P·e at a gives θ(x) = (P e/GJ)·x(L − a)/L (x ≤ a), a(L − x)/L
  // (x ≥ a), the string's influence line; θ(3) − θ(0) adds every load's share. LM71 (EN 1991-2 6.3.2 Fig 6.1):
  // 4 × 250 kN at 1.6 m and 80 kN/m beyond 0.8 m of the outer axles, here the group centred at x_c.
  const double q = 80e3, Q = 250e3;
  const StructureModel m = StructureModel::build(torsion_deck(0.1), std::nullopt);
  for (double x_c : {10.0, 3.0}) {
    std::vector<DeckLoad> loads;
    double hand = 0.0;  // GJ·θ(3) / e
    auto influence_at_3 = [&](double a) { return a >= 3 ? 3 * (L - a) / L : a * (L - 3) / L; };
    for (double d : {-2.4, -0.8, 0.8, 2.4}) {
      loads.push_back({x_c + d, Q});
      hand += Q * influence_at_3(x_c + d);
    }
    // The uniform part as nodal loads q·h (a node's share of its two half-elements), exact at the nodes of
    // the linear twist elements; the hand sum of the same nodal torques.
    const double h = 0.1;
    for (int i = 0; i <= static_cast<int>(std::lround(L / h)); ++i) {
      const double x = i * h;
      const double lo = std::max(0.0, x - h / 2), hi = std::min(L, x + h / 2);
      const double covered = std::max(0.0, std::min(hi, x_c - 3.2) - lo) + std::max(0.0, hi - std::max(lo, x_c + 3.2));
      if (covered <= 0) continue;
      loads.push_back({x, q * covered});
      hand += q * covered * influence_at_3(x);
    }
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
    for (const DeckLoad& p : loads) add_axle_loads(m, {{0.0, p.load_N}}, p.x_m, f);
    const Eigen::VectorXd u = static_displacement(m, f);
    const double theta3 = twist_at(m.bridge_beam(), 3.0, 1.0).evaluate(u) - twist_at(m.bridge_beam(), 0.0, 1.0).evaluate(u);
    const double theta_hand = -hand * e / GJ;  // a downward load at e > 0 twists the deck negative
    INFO("LM71 centred at " << x_c << " m: FE θ(3) − θ(0) = " << theta3 << ", hand " << theta_hand);
    CHECK(theta3 == Approx(theta_hand).epsilon(1e-9));
    // The rails' twist over the gauge s = 1.435 m: t = s·|Δθ| (EN 1990 A2 Figure A2.1), in mm.
    CHECK(1.435 * std::abs(theta3) * 1e3 == Approx(1.435 * std::abs(theta_hand) * 1e3).epsilon(1e-9));
  }
}

TEST_CASE("The passage's twist over 3 m: a slow eccentric moving force gives the static influence line's peak",
          "[engine][torsion][twist]") {
  // Fork supports: a torque T = P·e at a twists the window [x, x + 3] by (T/GJ)·(clamp(a − x, 0, 3) − 3a/L);
  // its largest |·| over a and x is 3·(T/GJ)·(1 − 3/L), the force at a = 3 m on the window [0, 3] (or its
  // mirror at L − 3). A force crossing at 1 m/s (α = v/(2 f_T1 L) = 0.0014) reads it quasi-statically.
  PassageInput in;
  in.bridge = torsion_deck(L / 40, 0.02);
  const double P = 1e5;
  in.axles = {{0.0, P}};
  in.speed_m_per_s = 1.0;
  in.solver.dt_s = 0.005;
  in.outputs.sections_m = {L / 2};
  const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
  const PassageResult r = run_moving_force_passage(m, in, false);
  const double hand = 3 * P * e / GJ * (1 - 3 / L);
  INFO("max |Δθ| over 3 m " << r.max_twist_3m_rad << " rad at x = " << r.max_twist_3m_x_m << ", hand " << hand);
  CHECK(r.max_twist_3m_rad == Approx(hand).epsilon(5e-3));
  CHECK((r.max_twist_3m_x_m == Approx(0.0).margin(1e-9) || r.max_twist_3m_x_m == Approx(L - 3)));
  // A planar deck records none; its other results are those of before (the recorder reads nothing more).
  PassageInput flat = in;
  flat.bridge = test::simply_supported(L, EI, mu, L / 40, 0.02);
  const PassageResult rf = run_moving_force_passage(StructureModel::build(flat.bridge, std::nullopt), flat, false);
  CHECK(rf.max_twist_3m_rad == 0.0);
}
