#pragma once
/// \file pollutant_plugin.hpp
/// The pollutant plug-in: a passive pollutant concentration carried by the flow and diffused (system
/// `pollutant_transport`, pollutant_transport.hpp). A case enables it with `plugins = ["pollutant"]` and sets
/// it up in `[plugin.pollutant]`:
///   diffusivity   K in m²/s (>= 0, default 0: carried without diffusion)
///   uniform       background concentration in kg/m³ (>= 0, default 0)
///   patch_peak    peak of a Gaussian patch in kg/m³ (>= 0; with it patch_centre = [x, y] in m and
///                 patch_sigma in m (> 0) are required): C0 += peak·exp(−|x − centre|²/(2σ²))
///   box_value     concentration added inside a box in kg/m³ (>= 0; with it box_x = [min, max] is required and
///                 box_y = [min, max] optional, every y if absent)
///   max_substeps  diffusion sub-steps allowed in one flow step (integer >= 1, default 100)
/// The concentration is the fluid column `pollutant_concentration`: write it with
/// `[output] columns = [..., "pollutant_concentration"]` and sample it at the gauges with
/// `[output] gauge_columns = ["pollutant_concentration"]`.

#include "engine/system_registry.hpp"
#include "systems/plugins/pollutant/pollutant_transport.hpp"

namespace swsph::plugins::pollutant {

/// The settings from a [plugin.pollutant] table; throws input_error naming the key for a value out of range or
/// an incomplete patch or box.
pollutant_settings settings_from(const engine::parameters& p);

/// Registers the system `pollutant_transport` and the plug-in `pollutant`.
void register_plugin(engine::system_registry& r);

}  // namespace swsph::plugins::pollutant
