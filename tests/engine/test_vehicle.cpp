// Multibody vehicles: natural frequencies against the closed forms of their uncoupled sub-systems, static
// axle loads against statics, and the ICE 2 preset against its published axle sequence.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "engine/coupled_passage.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {
std::vector<double> two_dof_frequencies_hz(const Eigen::Matrix2d& K, const Eigen::Matrix2d& M) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, M);
  return {std::sqrt(es.eigenvalues()[0]) / (2 * M_PI), std::sqrt(es.eigenvalues()[1]) / (2 * M_PI)};
}
}  // namespace

TEST_CASE("A bogie car on rigid track has the bounce and pitch frequencies of its sub-systems", "[engine][vehicle]") {
  // Symmetric car (Manchester benchmark, Iwnicki 1998): bounce couples body z with both bogies in phase,
  // pitch couples body θ with the bogies in antiphase, and each bogie pitches alone on its primary springs:
  //   bounce:  K = [2k₂, −2k₂; −2k₂, 2k₂ + 4k₁], M = diag(m_b, 2m_g)
  //   pitch:   K = [2k₂a², −2k₂a; −2k₂a, 2k₂ + 4k₁], M = diag(I_b, 2m_g), a = half the bogie distance
  //   bogie pitch: ω² = 2k₁(w/2)²/I_g (twice).
  const VehicleInput v = vehicle_preset("manchester");
  const TrainModel t = TrainModel::build({"one car", "", {v}});
  REQUIRE(t.n_dofs() == 6);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(t.stiffness()), Eigen::MatrixXd(t.mass()));
  std::vector<double> fe;
  for (int k = 0; k < 6; ++k) fe.push_back(std::sqrt(es.eigenvalues()[k]) / (2 * M_PI));

  const double k1 = v.primary_stiffness_N_per_m, k2 = v.secondary_stiffness_N_per_m, a = v.bogie_centre_distance_m / 2;
  Eigen::Matrix2d Kb, Mb, Kp, Mp;
  Kb << 2 * k2, -2 * k2, -2 * k2, 2 * k2 + 4 * k1;
  Mb << v.body_mass_kg, 0, 0, 2 * v.bogie_mass_kg;
  Kp << 2 * k2 * a * a, -2 * k2 * a, -2 * k2 * a, 2 * k2 + 4 * k1;
  Mp << v.body_pitch_inertia_kgm2, 0, 0, 2 * v.bogie_mass_kg;
  std::vector<double> expected = two_dof_frequencies_hz(Kb, Mb);
  for (double f : two_dof_frequencies_hz(Kp, Mp)) expected.push_back(f);
  const double bogie_pitch = std::sqrt(2 * k1 * std::pow(v.wheelbase_m / 2, 2) / v.bogie_pitch_inertia_kgm2) / (2 * M_PI);
  expected.push_back(bogie_pitch);
  expected.push_back(bogie_pitch);
  std::sort(expected.begin(), expected.end());
  for (int k = 0; k < 6; ++k) CHECK(fe[k] == Approx(expected[k]).epsilon(1e-9));
  // The body bounces near 1 Hz and pitches below it, as a passenger coach should.
  CHECK(expected[0] > 0.5);
  CHECK(expected[1] < 1.5);
}

TEST_CASE("A single sprung mass on rigid ground bounces at √(k/m)/2π", "[engine][vehicle]") {
  VehicleInput v;
  v.kind = VehicleInput::Kind::sprung_mass;
  v.name = "sprung mass";
  v.body_mass_kg = 20000;
  v.wheelset_mass_kg = 2000;
  v.primary_stiffness_N_per_m = 2e6;
  const TrainModel t = TrainModel::build({"sm", "", {v}});
  REQUIRE(t.n_dofs() == 1);
  CHECK(std::sqrt(t.stiffness().coeff(0, 0) / t.mass().coeff(0, 0)) == Approx(std::sqrt(2e6 / 20000.0)));
  REQUIRE(t.wheels().size() == 1);
  CHECK(t.wheels()[0].static_load_N == Approx(22000 * standard_gravity));
}

TEST_CASE("Static axle loads follow statics for an off-centre body, on rigid and on flexible track",
          "[engine][vehicle][statics]") {
  VehicleInput v = vehicle_preset("ICE2_coach");
  const double L = v.bogie_centre_distance_m, c = 7.0;  // centre of mass 7 m behind the front bogie
  v.body_cg_from_front_bogie_m = c;
  const TrainModel t = TrainModel::build({"coach", "", {v}});
  const double g = standard_gravity;
  const double front_bogie = v.body_mass_kg * g * (L - c) / L, rear_bogie = v.body_mass_kg * g * c / L;
  const double front_axle = (front_bogie + v.bogie_mass_kg * g) / 2 + v.wheelset_mass_kg * g;
  const double rear_axle = (rear_bogie + v.bogie_mass_kg * g) / 2 + v.wheelset_mass_kg * g;
  REQUIRE(t.wheels().size() == 4);
  CHECK(t.wheels()[0].static_load_N == Approx(front_axle).epsilon(1e-10));
  CHECK(t.wheels()[1].static_load_N == Approx(front_axle).epsilon(1e-10));
  CHECK(t.wheels()[2].static_load_N == Approx(rear_axle).epsilon(1e-10));
  CHECK(t.wheels()[3].static_load_N == Approx(rear_axle).epsilon(1e-10));

  // Two bogies and two axles per bogie are statically determinate: on the flexible track and bridge the
  // contact forces are the same, and they sum to the weight.
  const StructureModel s = StructureModel::build(test::simply_supported(36.0, 1.722e11, 15575, 0.6), track_preset("zhai2004"));
  const CoupledStatics st = coupled_static_equilibrium(s, t, 20.0);
  double sum = 0.0;
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(st.contact_force_N[j] == Approx(t.wheels()[j].static_load_N).epsilon(1e-8));
    sum += st.contact_force_N[j];
  }
  CHECK(sum == Approx(t.total_mass_kg() * g).epsilon(1e-10));
}

TEST_CASE("Articulated sets share Jacobs bogies and carry their whole weight", "[engine][vehicle][statics]") {
  const TrainModel es = TrainModel::build(train_preset("Eurostar"));
  // Power car (4 axles) + 9 trailers on 10 bogies + mirrored half + power car: 2·4 + 2·10·2 axles.
  CHECK(es.wheels().size() == 48u);
  double sum = 0.0;
  for (const Wheel& w : es.wheels()) {
    CHECK(w.static_load_N > 0);
    sum += w.static_load_N;
  }
  CHECK(sum == Approx(es.total_mass_kg() * standard_gravity).epsilon(1e-10));
}

TEST_CASE("The ICE 2 multibody preset has the IAPF axle sequence and loads", "[engine][vehicle][ice2]") {
  // IAPF Annex C.2 (via eurocode-and-data.md §4.1): power car 0, 3.00, 11.46, 14.46 m at 195 kN; coaches
  // at 112 kN from 19.31 m, pitch 26.40 m; rear power car 336.06, 339.06, 347.52, 350.52 m.
  const TrainModel t = TrainModel::build(train_preset("ICE2"));
  REQUIRE(t.wheels().size() == 56u);
  std::vector<double> iapf = {0, 3.00, 11.46, 14.46};
  for (int k = 0; k < 12; ++k)
    for (double x : {19.31, 21.81, 38.31, 40.81}) iapf.push_back(x + 26.40 * k);
  for (double x : {336.06, 339.06, 347.52, 350.52}) iapf.push_back(x);
  for (std::size_t j = 0; j < 56; ++j) {
    CHECK(t.wheels()[j].offset_m == Approx(iapf[j]).margin(1e-9));
    const double published = (j < 4 || j >= 52) ? 195e3 : 112e3;
    CHECK(t.wheels()[j].static_load_N == Approx(published).epsilon(0.006));  // masses of Doménech et al. 2014
  }
}

TEST_CASE("Bad vehicle data is refused with the vehicle and the quantity", "[engine][vehicle][input]") {
  VehicleInput v = vehicle_preset("manchester");
  v.secondary_stiffness_N_per_m = -1;
  CHECK_THROWS_WITH(TrainModel::build({"t", "", {v}}), Catch::Contains("manchester") && Catch::Contains("secondary_stiffness"));
  VehicleInput shared = vehicle_preset("eurostar_EC2_8");
  CHECK_THROWS_WITH(TrainModel::build({"t", "", {shared}}), Catch::Contains("front_bogie_shared"));
}
