#pragma once
// Case expansion: groups × trains × band sets × speeds × realisations, in that (fixed) order. The smooth
// rail is a band set of its own with one realisation; groups that do not use irregularities (moving
// forces, modal) run the smooth rail only. Each case has a stable key
//   <group>/<train>/<band set>/<speed>kmh/r<k>
// that depends on the campaign's content only (not on the order of expansion or on threads), and the
// seed of its random profile. Realisation k of a band set is a pure function of (campaign seed, k):
// the same random phases at every speed, in every train group and in every nested band set (common
// random numbers, psd/realisation.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"

namespace viaduct::campaigns {

struct Case {
  int index = 0;  // position in the expansion order: the order of every reduction and export
  std::string key;
  int group = 0, train = 0, band = 0, speed = 0;  // indices into the campaign
  int realisation = 0;                            // k (0 for the smooth rail)
  std::uint64_t seed = 0;                         // campaign seed (0 for the smooth rail)
  double speed_m_per_s = 0.0;
};

// Speeds in keys: km/h with up to 6 significant digits ("300", "187.5").
std::string speed_label_kmh(double speed_m_per_s);

// The number of cases without building them (for the max_cases check).
std::size_t count_cases(const Campaign& campaign);
std::vector<Case> expand_cases(const Campaign& campaign);

// Band sets a group runs: indices into campaign.irregularities.band_sets.
std::vector<int> group_band_sets(const Campaign& campaign, const TrainGroup& group);

}  // namespace viaduct::campaigns
