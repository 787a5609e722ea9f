#include "campaigns/file/expansion.hpp"

#include <cstdio>
#include <set>
#include <stdexcept>

namespace viaduct::campaigns {

std::string speed_label_kmh(double speed_m_per_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", speed_m_per_s * 3.6);
  return buf;
}

std::vector<int> group_band_sets(const Campaign& campaign, const TrainGroup& group) {
  std::vector<int> out;
  const auto& sets = campaign.irregularities.band_sets;
  for (int b = 0; b < static_cast<int>(sets.size()); ++b)
    if (group.uses_irregularities() || sets[b].smooth) out.push_back(b);
  if (out.empty()) out.push_back(-1);  // no smooth set requested: non-interaction groups still run smooth
  return out;
}

std::size_t count_cases(const Campaign& campaign) {
  std::size_t n = 0;
  for (const auto& g : campaign.groups)
    for (int b : group_band_sets(campaign, g)) {
      const bool smooth = b < 0 || campaign.irregularities.band_sets[b].smooth;
      n += g.trains.size() * g.speeds_m_per_s.size() * (smooth || g.realisation >= 0 ? 1 : campaign.irregularities.realisations);
    }
  return n;
}

std::vector<Case> expand_cases(const Campaign& campaign) {
  std::vector<Case> cases;
  std::set<std::string> keys;
  for (int gi = 0; gi < static_cast<int>(campaign.groups.size()); ++gi) {
    const TrainGroup& g = campaign.groups[gi];
    const std::vector<int> bands = group_band_sets(campaign, g);
    for (int ti = 0; ti < static_cast<int>(g.trains.size()); ++ti)
      for (int b : bands) {
        const bool smooth = b < 0 || campaign.irregularities.band_sets[b].smooth;
        const std::string band_name = b < 0 ? "smooth" : campaign.irregularities.band_sets[b].name;
        // A joined uncertain run sees one realisation of the rail: its own (campaigns/file/uncertain.hpp).
        const int n_real = smooth || g.realisation >= 0 ? 1 : campaign.irregularities.realisations;
        const int k0 = smooth || g.realisation < 0 ? 0 : g.realisation;
        for (int si = 0; si < static_cast<int>(g.speeds_m_per_s.size()); ++si)
          for (int k = k0; k < k0 + n_real; ++k) {
            Case c;
            c.index = static_cast<int>(cases.size());
            c.group = gi;
            c.train = ti;
            c.band = b;
            c.speed = si;
            c.realisation = k;
            c.seed = smooth ? 0 : campaign.irregularities.seed;
            c.speed_m_per_s = g.speeds_m_per_s[si];
            c.key = g.name + "/" + g.trains[ti].name + "/" + band_name + "/" + speed_label_kmh(c.speed_m_per_s) + "kmh/r" +
                    std::to_string(k);
            // Two speeds 1e-6 km/h apart would share a label: refuse rather than merge their results.
            if (!keys.insert(c.key).second) throw std::invalid_argument("two cases share the key " + c.key);
            cases.push_back(std::move(c));
          }
      }
  }
  return cases;
}

}  // namespace viaduct::campaigns
