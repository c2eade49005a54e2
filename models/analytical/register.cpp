#include "models/analytical/register.hpp"

#include "models/analytical/jgj_model.hpp"
#include "models/analytical/kaplan_model.hpp"

namespace pumpsim {

void register_analytical_models(ModelRegistry& registry) {
  registry.add("kaplan",
               "Kaplan et al. lubricating layer, eq. (13) in SI units, plug and sheared regimes "
               "(e = 3 mm, k = 1 by default)",
               [](const ModelOptions& o, const DataTables&) { return KaplanModel::make(o); });
  registry.add("jgj", "Chinese pumping code JGJ/T 10 appendix B: loss per metre from the slump",
               [](const ModelOptions& o, const DataTables&) { return JgjModel::make(o); });
}

}  // namespace pumpsim
