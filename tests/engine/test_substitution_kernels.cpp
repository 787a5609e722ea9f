// The substitution kernels (engine/substitution_kernels.hpp): the AVX2 and AVX-512 sets give the build's bits, and
// k interleaved columns give each column's one-column result, on a real track–bridge step matrix.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "engine/newmark.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

struct Outputs {
  std::vector<double> Z, U, W1, W2, X, worst;
};

// forward_newmark, then backward_newmark (state) and, on a copy of z, backward (solution), k columns.
Outputs run(const kernels::KernelSet& set, const NewmarkSystem& f, const NewmarkRecurrence& r, int k,
            const std::vector<double>& F, const std::vector<double>& U0, const std::vector<double>& W10,
            const std::vector<double>& W20) {
  Outputs o;
  const std::size_t nk = static_cast<std::size_t>(f.size()) * k;
  o.Z.assign(nk, 0.0);
  o.U = U0, o.W1 = W10, o.W2 = W20;
  o.X.assign(nk, 0.0);
  o.worst.assign(static_cast<std::size_t>(k), 0.0);
  const kernels::FactorArrays a = f.arrays();
  set.forward_newmark(k, a, F.data(), o.W1.data(), o.W2.data(), o.Z.data());
  std::vector<double> z2 = o.Z;
  set.backward(k, a, z2.data(), o.X.data());
  set.backward_newmark(k, a, o.Z.data(), r, o.U.data(), o.W1.data(), o.W2.data(), o.worst.data());
  return o;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Column c of an n × k interleaved vector.
std::vector<double> column(const std::vector<double>& x, int k, int c) {
  std::vector<double> out;
  for (std::size_t i = static_cast<std::size_t>(c); i < x.size(); i += k) out.push_back(x[i]);
  return out;
}

}  // namespace

TEST_CASE("Substitution kernels: every column of a block is its one-column result, on every instruction set",
          "[engine][solver][block]") {
  const StructureModel s =
      StructureModel::build(test::simply_supported(12.0, 1.722e10, 15575, 0.6, 0.01), track_preset("zhai2004"));
  const NewmarkRecurrence r(4e-4, 0.2525, 0.505);
  const NewmarkSystem f(s.mass(), s.damping(), s.stiffness(), r, FillOrdering::metis);
  const NewmarkRecurrence r_alpha(4e-4, 0.3025, 0.6, 0.0, 0.1);  // HHT-α, α_f = 0.1 (Hilber et al. 1977)
  const NewmarkSystem f_alpha(s.mass(), s.damping(), s.stiffness(), r_alpha, FillOrdering::metis);
  const int n = f.size();
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const std::vector<const kernels::KernelSet*> sets = kernels::kernel_sets();
  INFO("sets: " << sets.size() << ", chosen: " << kernels::kernels().name);
  for (int k : {1, 2, 3, 8, 16}) {
    INFO("k = " << k);
    const std::size_t nk = static_cast<std::size_t>(n) * k;
    std::vector<double> F(nk), U(nk), W1(nk), W2(nk);
    for (auto* v : {&F, &U, &W1, &W2})
      for (double& x : *v) x = d(rng) * 1e-3;
    const Outputs ref = run(kernels::build_kernels(), f, r, k, F, U, W1, W2);
    // Every instruction set: the same bits, for Newmark and for generalised-α (the α_f-point update).
    for (const auto* set : sets) {
      INFO(set->name);
      const Outputs o = run(*set, f, r, k, F, U, W1, W2);
      CHECK(same_bits(o.Z, ref.Z));
      CHECK(same_bits(o.U, ref.U));
      CHECK(same_bits(o.W1, ref.W1));
      CHECK(same_bits(o.W2, ref.W2));
      CHECK(same_bits(o.X, ref.X));
      CHECK(same_bits(o.worst, ref.worst));
      const Outputs ga = run(*set, f_alpha, r_alpha, k, F, U, W1, W2),
                    ga_ref = run(kernels::build_kernels(), f_alpha, r_alpha, k, F, U, W1, W2);
      CHECK(same_bits(ga.U, ga_ref.U));
      CHECK(same_bits(ga.W1, ga_ref.W1));
      CHECK(same_bits(ga.W2, ga_ref.W2));
      CHECK(same_bits(ga.worst, ga_ref.worst));
    }
    // Every column: the one-column kernels on that column alone.
    for (int c = 0; c < k; ++c) {
      const Outputs one = run(kernels::kernels(), f, r, 1, column(F, k, c), column(U, k, c), column(W1, k, c), column(W2, k, c));
      CHECK(same_bits(one.U, column(ref.U, k, c)));
      CHECK(same_bits(one.W2, column(ref.W2, k, c)));
      CHECK(same_bits(one.X, column(ref.X, k, c)));
      CHECK(one.worst[0] == ref.worst[c]);
    }
    // A NaN in one column: that column's worst is NaN on every set, the others' unchanged.
    if (k > 1) {
      std::vector<double> F_nan = F;
      F_nan[static_cast<std::size_t>(n / 2) * k + 1] = std::nan("");
      for (const auto* set : sets) {
        INFO(set->name);
        const Outputs o = run(*set, f, r, k, F_nan, U, W1, W2);
        CHECK(std::isnan(o.worst[1]));
        for (int c = 0; c < k; ++c)
          if (c != 1) CHECK(o.worst[c] == ref.worst[c]);
      }
    }
    // And the solve is a solve: X = A⁻¹ (F + M W1 + C W2) for column 0, to rounding.
    const std::vector<double> x0 = column(ref.X, k, 0), w10 = column(W1, k, 0), w20 = column(W2, k, 0);
    const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(column(F, k, 0).data(), n) +
                              s.mass() * Eigen::Map<const Eigen::VectorXd>(w10.data(), n) +
                              s.damping() * Eigen::Map<const Eigen::VectorXd>(w20.data(), n);
    const Eigen::VectorXd res =
        (s.stiffness() + r.m0 * s.mass() + r.c1 * s.damping()) * Eigen::Map<const Eigen::VectorXd>(x0.data(), n) - b;
    CHECK(res.lpNorm<Eigen::Infinity>() < 1e-9 * b.lpNorm<Eigen::Infinity>());
  }
}
