// viaduct modes MODEL.json [-n N] [--train-at-m X | --sweep-m FROM,TO,STEP]: natural frequencies of the
// structure (track + bridge, or bare bridge) and of the bridge alone; with MODEL.json's train parked
// (leading wheel at x, from the bridge's left end) the coupled frequencies, and along a sweep of positions
// the first bridge-dominated frequency against Frýba's concentrated-mass estimate (seed §4.1, Figure 11).
#include <filesystem>
#include <iostream>
#include <limits>

#include "campaigns/file/campaign.hpp"
#include "eurocode/modal_solver.hpp"
#include "commands.hpp"
#include "engine/coupled_passage.hpp"
#include "engine/lateral.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/modes.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "output_files.hpp"
#include "input/output_safety.hpp"

namespace viaduct::cli {

namespace {

bool modes_root_is_campaign(const nlohmann::json& root) {
  return root.is_object() && root.contains("schema") && root["schema"].is_string() &&
         root["schema"].get<std::string>() == campaigns::campaign_schema;
}

// A campaign's /bridge as MODEL.json reads it: deck_width_m and gauge_m are the campaign's keys
// (campaigns/file/tracks.hpp, validated by parse_campaign), which no frequency reads.
nlohmann::json modes_bridge_of(const nlohmann::json& root, bool& campaign_keys) {
  nlohmann::json bridge = root.at("bridge");
  campaign_keys = false;
  if (modes_root_is_campaign(root) && bridge.is_object())
    for (const char* key : {"deck_width_m", "gauge_m"}) campaign_keys = bridge.erase(key) > 0 || campaign_keys;
  return bridge;
}

// MODEL.json's modal groups' deck with track k loaded (issue 40), as campaigns::modal_track_bridge makes a
// campaign's: the settled structure (settle_track_mass took the loaded track's m·e_L² off where the given polar
// moment held the track) with track k's instead, then the track's mass on the deck and its m·e_k².
BridgeInput modes_modal_track_deck(const BridgeInput& settled, const std::optional<TrackInput>& track, bool given_includes_track,
                                   int k) {
  BridgeInput b = settled;
  const double eL = settled.loaded_eccentricity_m();
  b.loaded_track = k;
  const double m = track_mass_on_deck_kg_per_m(track), ek = b.loaded_eccentricity_m();
  if (given_includes_track)
    for (double& ip : b.torsional_inertia_kgm2_per_m) ip += m * (eL * eL - ek * ek);
  for (double& mu : b.mass_kg_per_m) mu += m;
  for (auto& span : b.segments)
    for (SpanSegment& s : span) s.mass_kg_per_m += m;
  for (double& ip : b.torsional_inertia_kgm2_per_m) ip += m * ek * ek;
  return b;
}

std::vector<std::string> modes_kinds_of(const StructureModel& model, const Eigen::MatrixXd& shapes) {
  std::vector<std::string> kinds;
  for (int k = 0; k < shapes.cols(); ++k)
    kinds.push_back(eurocode::is_torsional_mode(model, shapes.col(k)) ? "torsional" : "bending");
  return kinds;
}

}  // namespace

nlohmann::json modes_json(const nlohmann::json& root, const std::string& base_dir, const ModesRequest& request) {
  const JsonObject o(root, "");
  if (!o.has("bridge")) (void)o.at("bridge");  // names the missing key
  bool campaign_keys = false;
  BridgeInput bridge = parse_bridge(modes_bridge_of(root, campaign_keys), o.pointer("bridge"), false, /*allow_torsion=*/true);
  const std::optional<TrackInput> track = o.has("track") ? parse_track(o.at("track"), o.pointer("track")) : std::nullopt;
  // A campaign of a deck with torsion (issue 40), or one stating the campaign's deck keys: read as the campaign
  // reads it (its deck width, gauge and tracks checked; a planar campaign without them as before).
  std::optional<campaigns::Campaign> campaign;
  if (modes_root_is_campaign(root) && (bridge.has_torsion() || campaign_keys))
    campaign = campaigns::parse_campaign(root, base_dir);
  const bool given_includes_track = track && bridge.mass_includes_track.value_or(false);
  (void)settle_track_mass(bridge, track, o.pointer("bridge"), false);
  const StructureModel model = StructureModel::build(bridge, track);
  const int n = std::min(request.n_modes, model.n_dofs() - 1);
  const ModalResult modes = compute_modes(model.stiffness(), model.mass(), n);
  nlohmann::json out;
  out["dofs"] = model.n_dofs();
  out["frequencies_hz"] = modes.frequencies_hz;
  std::vector<double> fraction;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    fraction.push_back(phi.dot(model.bridge_mass() * phi));
  }
  // Share of each mode's kinetic energy in the deck: > 0.5 marks a bridge-dominated mode.
  out["bridge_mass_fraction"] = fraction;
  if (model.bridge_beam().has_twist()) {
    // A deck with torsion (issue 40): the share in the deck's twist too, and the deck's modes split into
    // bending (most energy in its bending mass) and torsional ones (most in its twist), side by side.
    std::vector<double> twist;
    std::vector<double> bending_hz, torsional_hz;
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd phi = modes.shapes.col(k);
      twist.push_back(phi.dot(model.deck_twist_mass() * phi));
      if (fraction[static_cast<std::size_t>(k)] > 0.5) bending_hz.push_back(modes.frequencies_hz[k]);
      if (twist.back() > 0.5) torsional_hz.push_back(modes.frequencies_hz[k]);
    }
    out["torsion_mass_fraction"] = twist;
    out["bending_frequencies_hz"] = bending_hz;
    out["torsional_frequencies_hz"] = torsional_hz;
    out["loaded_track_eccentricity_m"] = bridge.loaded_eccentricity_m();
  }
  if (bridge.has_lateral()) {
    // The deck's lateral bending (issue 40): its own beam, decoupled from the vertical one (a straight deck,
    // shear centre on its axis), laterally restrained at every bearing, with the track's mass on it
    // (engine/lateral.hpp).
    const StructureModel lateral = StructureModel::build(lateral_beam(bridge, track_mass_on_deck_kg_per_m(track)), std::nullopt);
    out["lateral_frequencies_hz"] =
        compute_modes(lateral.stiffness(), lateral.mass(), std::min(request.n_modes, lateral.n_dofs() - 1)).frequencies_hz;
  }
  if (request.shapes) {
    const BeamMesh& deck = model.bridge_beam();
    nlohmann::json list = nlohmann::json::array();
    for (int k = 0; k < n; ++k) {
      std::vector<double> w;
      double peak = 0.0;
      for (int i = 0; i < deck.n_nodes(); ++i) {
        w.push_back(deck.w_dof[i] >= 0 ? modes.shapes(deck.w_dof[i], k) : 0.0);
        peak = std::max(peak, std::abs(w.back()));
      }
      if (peak > 0)
        for (double& v : w) v /= peak;
      list.push_back({{"frequency_hz", modes.frequencies_hz[k]}, {"w", w}});
    }
    out["deck_x_m"] = deck.node_x;
    out["deck_mode_shapes"] = list;
  }
  if (track) {
    const StructureModel bare = StructureModel::build(bridge, std::nullopt);
    const int nb = std::min(request.n_modes, bare.n_dofs() - 1);
    out["bridge_alone_frequencies_hz"] = compute_modes(bare.stiffness(), bare.mass(), nb).frequencies_hz;
    // What a campaign's modal (HSLM) groups analyse: the deck with the track's mass, no track DOFs
    // (campaigns/file/campaign.hpp modal_bridge); its n0 agrees with the track model's bridge mode.
    if (!bridge.has_torsion()) {
      const StructureModel lumped = StructureModel::build(campaigns::modal_bridge(bridge, track), std::nullopt);
      out["modal_groups_frequencies_hz"] =
          compute_modes(lumped.stiffness(), lumped.mass(), std::min(request.n_modes, lumped.n_dofs() - 1)).frequencies_hz;
    } else {
      // A deck with torsion (issue 40): the modal groups run once per loaded track, each on the deck with the
      // track's mass and its m·e_k² about the deck's axis (campaigns::modal_track_bridge), bending and
      // torsional modes kept alike up to the cut-off (eurocode/modal_solver.hpp). A campaign's own decks
      // (parse_campaign validates it, deck_width_m and gauge_m too); MODEL.json's the same arithmetic.
      // modal_groups_frequencies_hz: the loaded track's n lowest (MODEL.json's loaded_track; a campaign's
      // track 0), each labelled in modal_groups_mode_kinds; modal_groups_tracks: per track what its modal
      // basis keeps, up to the EN cut-off max(30 Hz, 1.5 n0, max(n3, n3,T)) (A2.4.4.2.1(4)P [M]).
      const int n_tracks = bridge.track_eccentricity_m.empty() ? 1 : static_cast<int>(bridge.track_eccentricity_m.size());
      const int loaded = campaign ? 0 : bridge.loaded_track;
      nlohmann::json per_track = nlohmann::json::array();
      for (int k = 0; k < n_tracks; ++k) {
        const BridgeInput deck = campaign ? campaigns::modal_track_bridge(*campaign, 0, k)
                                          : modes_modal_track_deck(bridge, track, given_includes_track, k);
        const StructureModel lumped = StructureModel::build(deck, std::nullopt);
        if (k == loaded) {
          const ModalResult low =
              compute_modes(lumped.stiffness(), lumped.mass(), std::min(request.n_modes, lumped.n_dofs() - 1));
          out["modal_groups_frequencies_hz"] = low.frequencies_hz;
          out["modal_groups_mode_kinds"] = modes_kinds_of(lumped, low.shapes);
        }
        const eurocode::ModalBasis basis = eurocode::build_deck_modal_basis(lumped, eurocode::ModalBasisOptions{});
        per_track.push_back({{"track", k},
                             {"eccentricity_m", deck.loaded_eccentricity_m()},
                             {"en_cutoff_hz", basis.cutoff_hz},
                             {"frequencies_hz", basis.frequencies_hz},
                             {"mode_kinds", modes_kinds_of(lumped, basis.shapes)}});
      }
      out["modal_groups_tracks"] = per_track;
    }
    out["track_mass_on_deck_kg_per_m"] = track_mass_on_deck_kg_per_m(track);
  }
  out["rayleigh"] = {{"alpha_per_s", model.rayleigh().alpha_per_s},
                     {"beta_s", model.rayleigh().beta_s},
                     {"fitted_at_hz", {model.rayleigh().frequency_i_hz, model.rayleigh().frequency_j_hz}}};
  if (!std::isnan(request.train_at_m) || !request.sweep_m.empty()) {
    if (!o.has("train")) throw InputError("/train", "missing, expected a train to park (--train-at-m, --sweep-m)");
    const TrainModel train = TrainModel::build(parse_train(o.at("train"), o.pointer("train"), base_dir));
    if (!std::isnan(request.train_at_m)) {
      const ParkedModes p =
          parked_train_modes(model, train, request.train_at_m, std::min(n + train.n_dofs(), model.n_dofs() - 1));
      out["parked"] = {{"train", train.name()},
                       {"leading_wheel_x_m", request.train_at_m},
                       {"frequencies_hz", p.frequencies_hz},
                       {"bridge_mass_fraction", p.bridge_mass_fraction},
                       {"first_bridge_frequency_hz",
                        p.first_bridge_mode >= 0 ? nlohmann::json(p.frequencies_hz[p.first_bridge_mode]) : nlohmann::json()},
                       {"fryba_concentrated_mass_hz", concentrated_mass_frequency_hz(model, train, request.train_at_m)}};
    }
    if (!request.sweep_m.empty()) {
      if (!(request.sweep_m[2] > 0) || request.sweep_m[1] < request.sweep_m[0])
        throw std::invalid_argument("--sweep-m FROM,TO,STEP: expected FROM <= TO and STEP > 0");
      if (!((request.sweep_m[1] - request.sweep_m[0]) / request.sweep_m[2] <= 10000.0))  // 0,20,1e-9 hung (issue 18)
        throw std::invalid_argument(
            "--sweep-m FROM,TO,STEP: expected at most 10000 positions, found " +
            format_number(std::floor((request.sweep_m[1] - request.sweep_m[0]) / request.sweep_m[2]) + 1));
      nlohmann::json rows = nlohmann::json::array();
      const int m = std::min(train.n_dofs() + 6, model.n_dofs() + train.n_dofs() - 1);
      for (double x = request.sweep_m[0]; x <= request.sweep_m[1] + 1e-9 * request.sweep_m[2]; x += request.sweep_m[2]) {
        const ParkedModes p = parked_train_modes(model, train, x, m);
        rows.push_back({{"leading_wheel_x_m", x},
                        {"bridge_frequency_hz",
                         p.first_bridge_mode >= 0 ? nlohmann::json(p.frequencies_hz[p.first_bridge_mode]) : nlohmann::json()},
                        {"fryba_concentrated_mass_hz", concentrated_mass_frequency_hz(model, train, x)}});
      }
      out["sweep"] = rows;
    }
  }
  return out;
}

void add_modes_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("modes", "Natural frequencies of MODEL.json's structure (optionally with its train parked), as JSON");
  static std::string model_path;
  static ModesRequest request;
  cmd->add_option("MODEL", model_path, "MODEL.json (bridge, track and, for a parked train, train are read)")->required();
  cmd->add_option("-n,--modes", request.n_modes, "number of modes")->check(CLI::Range(1, max_modes));
  cmd->add_option("--train-at-m", request.train_at_m, "park MODEL.json's train with its leading wheel at this x (m)");
  cmd->add_option("--sweep-m", request.sweep_m,
                  "FROM,TO,STEP: leading-wheel positions (m) for the frequency-against-position sweep")
      ->delimiter(',')
      ->expected(3);
  cmd->add_flag("--shapes", request.shapes, "also print each mode's deck shape (w at the bridge nodes, max |w| = 1)");
  cmd->callback([] {
    run_guarded([] {
      const std::string base_dir = std::filesystem::path(model_path).parent_path().string();
      std::cout << viaduct::printable(modes_json(read_json_file(model_path), base_dir, request).dump(2), true) << "\n";
      return exit_ok;
    });
  });
}

}  // namespace viaduct::cli
