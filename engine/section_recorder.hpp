#pragma once
// Shared by the moving-force and interaction passages: the bridge sections and rail points a passage
// reports, their running extremes and their history columns. Internal to the engine.

#include <Eigen/Dense>

#include "engine/newmark_recurrence.hpp"
#include "engine/passage.hpp"

namespace viaduct {

class SectionRecorder {
 public:
  // Validates the requested points against the model (std::invalid_argument naming outputs.*).
  SectionRecorder(const StructureModel& model, const OutputRequest& request);

  // Appends this recorder's column names (after t_s, which the caller adds first).
  void add_columns(std::vector<std::string>& columns) const;
  // Updates the extremes from the structure state; appends the row's values when `row` is non-null.
  void record(const NewmarkStateView& state, std::vector<double>* row);
  void write_extremes(PassageResult& result) const;
  // Shear or reactions asked on a bare deck: record() reads the point loads standing on it, which the
  // caller puts in deck_loads() before (engine locate_load). With a track the deck carries only the track's
  // springs, which the probes hold.
  bool reads_deck_loads() const { return reads_loads_; }
  std::vector<LocatedLoad>& deck_loads() { return loads_; }

 private:
  struct Probe {
    DofCombination w;
    double x_m;
  };
  void record_forces(const NewmarkStateView& state, std::vector<double>* row);
  const StructureModel& model_;
  std::vector<Probe> sections_, rail_;
  std::vector<TwistCombination> twist_;  // per section, a deck with torsion only (issue 40): e·φ under the loaded track
  // and φ itself (e = 1): its acceleration φ̈ is the history's "twist_a_rad_s2@x=…" (after the rail's columns),
  // from which a campaign reads any other line of the deck, w + e'·φ = (w + e·φ) + (e' − e)·φ.
  std::vector<TwistCombination> phi_;
  // The rails' twist over 3 m (EN 1990 A2.4.4.2.2), issue 40: φ(x + 3 m) − φ(x) on every window of one deck
  // starting at a node or a node − 3 m (φ is linear in an element, so those hold its extremes), its
  // largest |·| over the passage and the window's start. Empty on a planar deck: nothing is read.
  struct TwistWindow {
    TwistCombination begin, end;
    double x_m;
  };
  std::vector<TwistWindow> twist_windows_;
  double max_twist_3m_rad_ = 0.0, max_twist_3m_x_m_ = 0.0;
  std::vector<SectionExtremes> section_extremes_, rail_extremes_;
  // Issue 39 item 3: per section its shear on the left and right (empty probes: nothing asked), per
  // support its reaction; the loads on the deck this step.
  std::vector<DeckForceProbe> shear_left_, shear_right_, reaction_;
  std::vector<SupportExtremes> support_extremes_;
  std::vector<LocatedLoad> loads_;
  bool reads_loads_ = false, force_histories_ = false;
};

}  // namespace viaduct
