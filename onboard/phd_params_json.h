#pragma once
/// @file
/// The PHD filter's models (phd::PhdParams) as JSON, every field explicit, for the team file:
/// the robots of a team must run bit-identical models, so nothing is left to a default.
///
///   {"grid": {"origin": [0,0], "width": 60, "height": 60, "resolution": 1},
///    "initial_weight": 2.7e-4,
///    "target": {"motion": "random_walk", "max_speed": 1, "time_step": 1, "profile": "uniform",
///               "gaussian_sigma_fraction": 0.5, "survival": 0.99, "birth": "boundary",
///               "birth_rate": 0.01, "boundary_width": 1},
///    "sensor": {"range": 6, "range_sigma": 0.02, "bearing_sigma": 0.0349, "clutter_rate": 0.04,
///               "detection_table_range": […], "detection_table_probability": […],
///               "grid_spread_in_likelihood": true}}

#include <string>

#include <nlohmann/json.hpp>

#include "core/phd/phd_filter.h"

namespace cuvtrack::onboard {

/// The parameters as JSON (numbers exact: they parse back to the same bits).
[[nodiscard]] nlohmann::json PhdParamsJson(const phd::PhdParams& params);

/// Parses what PhdParamsJson writes. Throws TeamFileError (team_file.h) naming the field
/// below `where` ("tracking.sensor.range: missing").
[[nodiscard]] phd::PhdParams ParsePhdParams(const nlohmann::json& value, const std::string& where);

}  // namespace cuvtrack::onboard
