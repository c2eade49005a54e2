#include "models/analytical/register.hpp"

namespace pumpsim {
void register_analytical_models(ModelRegistry& registry) { (void)registry; }
}  // namespace pumpsim
