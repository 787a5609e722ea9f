// The constant factor and the Newmark system's step (both time loops) against dense linear algebra on a real model.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "engine/newmark.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {
// A short bridge with its track: a few hundred DOFs, every layer present, dense inverse affordable.
StructureModel small_model() {
  TrackInput track = track_preset("zhai2004");
  track.approach_m = 3.0;
  track.after_m = 3.0;
  return StructureModel::build(test::simply_supported(6.0, 1.722e10, 15575, 0.6, 0.01), track);
}
Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = u(g);
  return x;
}
}  // namespace

TEST_CASE("Entries of A⁻¹ from elimination-tree paths equal the dense inverse", "[engine][solver]") {
  const StructureModel m = small_model();
  const SparseMatrix A = m.stiffness() + 1.6e7 * m.mass() + 4e3 * m.damping();
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd Ainv = Eigen::MatrixXd(A).ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  for (FillOrdering ordering : {FillOrdering::metis, FillOrdering::amd}) {
    LdltFactor f(A, ordering);
    const int cap = f.max_depth() + 1;
    std::vector<int> node_p(cap), node_q(cap);
    std::vector<double> y_p(cap), yd_p(cap), y_q(cap), yd_q(cap);
    double worst = 0.0;
    for (int p = 0; p < n; p += 7)
      for (int q = 0; q < n; q += 5) {
        const int dp = f.inverse_path(p, node_p.data(), y_p.data(), yd_p.data());
        const int dq = f.inverse_path(q, node_q.data(), y_q.data(), yd_q.data());
        const double e = LdltFactor::inverse_entry(node_p.data(), yd_p.data(), dp, node_q.data(), y_q.data(), dq);
        worst = std::max(worst, std::abs(e - Ainv(p, q)));
      }
    CHECK(worst < 1e-10 * Ainv.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("The split solve and its path sums equal dense solutions", "[engine][solver]") {
  const StructureModel m = small_model();
  const SparseMatrix A = m.stiffness() + 1.6e7 * m.mass() + 4e3 * m.damping();
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd dense = Eigen::MatrixXd(A);
  LdltFactor f(A, FillOrdering::metis);
  const Eigen::VectorXd b = random_vector(n, 1);
  const Eigen::VectorXd x_ref = dense.ldlt().solve(b);
  Eigen::VectorXd x, z;
  f.solve(b, x);
  CHECK((x - x_ref).lpNorm<Eigen::Infinity>() < 1e-10 * x_ref.lpNorm<Eigen::Infinity>());
  // Entries of A⁻¹ b are path sums of the forward half.
  f.forward(b, z);
  const int cap = f.max_depth() + 1;
  std::vector<int> node(cap);
  std::vector<double> y(cap), yd(cap);
  for (int p = 0; p < n; p += 11) {
    const int d = f.inverse_path(p, node.data(), y.data(), yd.data());
    CHECK(LdltFactor::path_sum(node.data(), yd.data(), d, z) == Approx(x_ref[p]).margin(1e-10 * x_ref.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("The Newmark system's step: the products inside the forward substitution, the update inside the backward one",
          "[engine][solver]") {
  const StructureModel m = small_model();
  const NewmarkRecurrence rec(5e-4, 0.2525, 0.505);
  const NewmarkSystem sys(m.mass(), m.damping(), m.stiffness(), rec, FillOrdering::metis);
  const int n = sys.size();
  const Eigen::MatrixXd dense = Eigen::MatrixXd(m.stiffness() + rec.m0 * m.mass() + rec.c1 * m.damping());
  const Eigen::VectorXd b = random_vector(n, 1), w1 = random_vector(n, 2), w2 = random_vector(n, 3);
  // x = A⁻¹ (b + M w₁ + C w₂) with A = K + m0 M + c1 C.
  const Eigen::VectorXd rhs = b + m.mass() * w1 + m.damping() * w2;
  const Eigen::VectorXd xn_ref = dense.ldlt().solve(rhs);
  Eigen::VectorXd z(n), x(n);
  sys.forward(1, b.data(), w1.data(), w2.data(), z.data());
  sys.backward(1, z.data(), x.data());
  CHECK((x - xn_ref).lpNorm<Eigen::Infinity>() < 1e-10 * xn_ref.lpNorm<Eigen::Infinity>());
  // The backward half with the Newmark update inside: u' = the same solution, w₁', w₂' the recurrence's
  // (engine/newmark_recurrence.hpp) of every DOF, and max |u'|.
  Eigen::VectorXd u = random_vector(n, 4), w1s = w1, w2s = w2;
  const Eigen::VectorXd u_old = u;
  double worst = 0.0;
  sys.step(1, rec, b.data(), u.data(), w1s.data(), w2s.data(), z.data(), &worst);
  CHECK((u - xn_ref).lpNorm<Eigen::Infinity>() < 1e-10 * xn_ref.lpNorm<Eigen::Infinity>());
  CHECK(worst == Approx(u.cwiseAbs().maxCoeff()));
  for (int p = 0; p < n; p += 7) {
    CHECK(w1s[p] == Approx(rec.k[0] * u[p] + rec.k[1] * u_old[p] + rec.k[2] * w1[p] + rec.k[3] * w2[p]));
    CHECK(w2s[p] == Approx(rec.k[4] * u[p] + rec.k[5] * u_old[p] + rec.k[6] * w1[p] + rec.k[7] * w2[p]));
  }
  // A NaN in the right-hand side shows in the returned maximum (the passages' divergence check).
  Eigen::VectorXd b_nan = b;
  b_nan[n / 2] = std::numeric_limits<double>::quiet_NaN();
  sys.step(1, rec, b_nan.data(), u.data(), w1s.data(), w2s.data(), z.data(), &worst);
  CHECK(std::isnan(worst));
  CHECK_THROWS_AS(sys.forward(0, b.data(), w1.data(), w2.data(), z.data()), std::invalid_argument);
}

TEST_CASE("A matrix that is not positive definite is refused by name", "[engine][solver]") {
  SparseMatrix A(3, 3);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = -1.0;
  A.insert(2, 2) = 1.0;
  CHECK_THROWS_WITH(LdltFactor(A, FillOrdering::amd, "the test matrix"), "the test matrix is not positive definite");
}
