// Registers the DEM pressure model(s) in a registry.
#pragma once
#include "src/core/pressure_model.hpp"

namespace pumpsim {
void register_dem_models(ModelRegistry& registry);
}
