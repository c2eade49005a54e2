#include "models/dem/register.hpp"

namespace pumpsim {
void register_dem_models(ModelRegistry& registry) { (void)registry; }
}  // namespace pumpsim
