// Registers the analytical models (kaplan, jgj, ...) in a registry.
#pragma once
#include "src/core/pressure_model.hpp"

namespace pumpsim {
void register_analytical_models(ModelRegistry& registry);
}
