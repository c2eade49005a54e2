#include "models/dem/register.hpp"

#include "models/dem/cases/dem_tables.hpp"
#include "models/dem/pump/pump_model.hpp"

namespace pumpsim {

void register_dem_models(ModelRegistry& registry) {
  registry.add("dem",
               "reduced DEM of the pump case (Hao et al. 2021, 3.4.2), horizontal stage only, 100 mm straight "
               "pipe; minutes per case, results cached (`pumpsim dem cache --list`); not part of 'all'",
               dem::DemPressureModel::make, /*in_all=*/false, dem::dem_table_names());
}

}  // namespace pumpsim
