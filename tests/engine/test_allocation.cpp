// No heap allocation inside the time-step loop: a longer passage must allocate exactly as often (the
// allocations are those of set-up and output, not of the steps). Counts every malloc, calloc and realloc
// of this test program while enabled (glibc: the program's definitions interpose the C library's for the
// shared libraries too — CHOLMOD, KLU — and Eigen allocates through malloc; operator new ends there too).
#include <catch2/catch.hpp>

#include <cmath>

#include <atomic>
#include <cstdlib>

#include "engine/coupled_passage.hpp"
#include "engine/passage.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "test_helpers.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}

using namespace viaduct;

namespace {
template <class F>
long count_allocations(F f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load();
}
}  // namespace

TEST_CASE("A moving-force passage does not allocate per time step", "[engine][allocation]") {
  PassageInput in;
  in.bridge = test::simply_supported(36.0, 1.722e11, 15575, 0.6, 0.005);
  in.track = track_preset("zhai2004");
  in.axles = {{0.0, 2e5}, {3.0, 2e5}};
  in.speed_m_per_s = 80.0;
  in.solver.dt_s = 5e-4;
  in.outputs.sections_m = {18.0};
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  in.solver.free_vibration_s = 0.5;
  const long shorter = count_allocations([&] { (void)run_moving_force_passage(s, in, false); });
  in.solver.free_vibration_s = 1.5;  // 2 000 more steps
  const long longer = count_allocations([&] { (void)run_moving_force_passage(s, in, false); });
  CHECK(longer == shorter);
}

TEST_CASE("An interaction passage does not allocate per time step", "[engine][allocation]") {
  const StructureModel s =
      StructureModel::build(test::simply_supported(36.0, 1.722e11, 15575, 0.6, 0.005), track_preset("zhai2004"));
  const TrainModel t = TrainModel::build({"two coaches", "", {vehicle_preset("ICE2_coach"), vehicle_preset("ICE2_coach")}});
  InteractionInput in;
  in.speed_m_per_s = 80.0;
  in.solver = {5e-4, 0.2525, 0.505, 0.0};
  in.outputs.sections_m = {18.0};
  // The extra steps change no wheel's place on or off the model: all 8 wheels are on from 0.6 s until
  // the leading one leaves at 1.2 s (a change of that set may resize the r × r Woodbury buffers).
  in.duration_s = 0.7;
  const long shorter = count_allocations([&] { (void)run_interaction_passage(s, t, in, false); });
  in.duration_s = 1.1;
  const long longer = count_allocations([&] { (void)run_interaction_passage(s, t, in, false); });
  CHECK(longer == shorter);
  // A block of four cases on four rails (issue 20): its memory is set up before the loop too.
  std::vector<InteractionInput> block(4, in);
  for (int c = 1; c < 4; ++c)
    block[c].irregularity =
        IrregularityProfile::sample([c](double x) { return 1e-4 * c * std::sin(0.7 * x); }, -150.0, 150.0, 0.1);
  for (auto& b : block) b.duration_s = 0.7;
  const long block_shorter = count_allocations([&] { (void)run_interaction_passages(s, t, block, false); });
  for (auto& b : block) b.duration_s = 1.1;
  const long block_longer = count_allocations([&] { (void)run_interaction_passages(s, t, block, false); });
  CHECK(block_longer == block_shorter);
  CHECK(block_shorter > shorter);  // the block did set up four cases
}
