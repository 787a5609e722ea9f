#pragma once
// The irregularity concepts as JSON input, one parser each (issue 21), shared by a campaign's
// /irregularities section (campaigns/file/campaign.cpp) and the SPEC of `viaduct profile`
// (psd/profile_spec.hpp): the spectrum, a band, the σ target (sigma_mm or an EN 13848 quality class),
// the scaling and the isolated defects. Errors are InputError at the value's JSON pointer
// (input/json_input.hpp); the library's own InvalidInput is rethrown there too.
#include <optional>
#include <string>
#include <vector>

#include "input/json_input.hpp"
#include "psd/bands.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/realisation.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {

// The library's message without its field, which the caller's pointer says ("bands/1: band D1 …" → "band D1 …").
std::string message_without_field(const InvalidInput& e);
// The library's InvalidInput as bad input at `pointer`.
[[noreturn]] void rethrow_at(const InvalidInput& e, const std::string& pointer);

// o's "psd": a preset's name (psd/spectrum.hpp) or {"table": [[n_cycles_per_m, S_m3], …]} (≥ 2 rows,
// both positive). `name` receives the preset's name or "table".
Spectrum parse_spectrum(const JsonObject& o, std::string& name);

// "D1", "D2", "D3" or {"wavelength_m": [lambda_min_m, lambda_max_m]}.
Band parse_band(const nlohmann::json& j, const std::string& pointer);
// A band as parse_band reads it back: its name for an EN 13848 band, else its wavelengths.
nlohmann::json band_json(const Band& b);

// The σ target in D1 (m): o's "sigma_mm", or its "quality" {"en13848_class", "speed_kmh"} (EN 13848-5
// via psd/quality.hpp; the speed defaults to line_speed_kmh where the caller knows one); 0 without
// either. Both at once are refused.
double parse_target_sigma_m(const JsonObject& o, std::optional<double> line_speed_kmh);

// o's "scaling": "scale_exact" (the default with a target), "scale_psd", or "none" (the default
// without); a scaling without a target, or "none" with one, is refused. `name` receives it.
Scaling parse_scaling(const JsonObject& o, double target_sigma_m, std::string& name);

// o's "defects": [{"type": "dip" | "bump", "x_m", "length_m", "depth_mm"}] (depth and length > 0).
std::vector<Defect> parse_defects(const JsonObject& o);
// A defect as parse_defects reads it back (depth in mm).
nlohmann::json defect_json(const Defect& d);

}  // namespace viaduct::psd
