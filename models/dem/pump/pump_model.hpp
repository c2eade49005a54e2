// The `dem` PressureModel: the reduced DEM pumping case (pump_case.hpp) asked for the loss per
// metre of a horizontal straight pipe. For each section of a case it runs, or finds in the result
// cache (models/dem/cache/result_cache.hpp), the pump case of the case's mix at the piston speed
// U = Q / (pi D^2 / 4) of the case's pipe, for the horizontal stage only: the plug starts where
// default_pump_case() puts it (its front before the bend) and the run ends after the start-up plus
// a horizontal window (kHorizontalWindow_s), or earlier when the front reaches the bend; the loss
// is the horizontal stage's mean piston pressure over the plug length, times the section length.
//
// Bends and rises (whole circuits): when a circuit has a bend or a section that rises, the model
// also runs (or finds cached) the whole case of the mix at that speed, horizontal -> 90 deg bend ->
// vertical (default_pump_case()'s span, the model's reduction), and takes from its stage means
//   a bend's excess:   (P_bend - P_horizontal) / (pi / 2) per radian of the bend's angle,
//   a rise's excess:   (P_vertical - P_horizontal) / L_plug per metre of rise (the plug's weight
//                      and whatever the vertical pipe adds to the friction),
// on top of the straight loss per metre along the section's length. One DEM bend (radius 0.35 m)
// stands for every bend radius: the radius is not resolved (stated in each bend's note).
//
// Built from the data tables it is given (the user's mix table where the command has --mixes; the
// bundled data/ otherwise: cases/dem_tables.hpp). Refused (InfeasibleError, saying why): pipe
// diameters other than the DEM pipe's (circuits/dem_pipe.csv), a case without a mix id, and mixes
// without rows in contact_parameters.csv; with cached_only, a case whose runs are not cached.
//
// ModelOptions (numbers, SI): mp_diameter_m, shear_modulus_scale, seed, threads (the reduction;
// defaults those of default_pump_case(), i.e. DemReduction unless the pump case sets its own),
// end_time_s, startup_s, plug_length_m (a shorter plug keeps its front where the default plug's
// is), cached_only (1: a case without a result in the cache or the bundled results is refused,
// not run: what the main job uses). predict() is const and thread-safe (the cache serialises runs
// of the same key).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/dem/cache/result_cache.hpp"
#include "models/dem/pump/pump_case.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim::dem {

// Horizontal window simulated after the start-up when no end time is given (0.2 s + 0.4 s
// = 0.6 s at the default start-up): the front of a default plug at 0.53 m/s is still 0.08 m
// before the bend then.
inline constexpr double kHorizontalWindow_s = 0.4;

// A run the engine stops as unstable (in practice its overlap guard; also a non-finite state or an
// energy blow-up, which a stiffer modulus with its own time step may cure too) is run once more at
// this shear-modulus scale when the requested one is below it, and the result says so
// ("retried_at_stiffer_modulus", the reduction it ran at). At the horizontal stage's G x 0.03 the
// break-out peak at 0.71 m/s overlaps 17-20 %; the whole case's G x 0.1 moves the horizontal
// pressure within the run-to-run noise (docs/dem-pump.md).
inline constexpr double kRetryShearModulusScale = kCoulombHorizontalShearModulusScale;

// The piston speed that carries flow Q through a full pipe of diameter D: U = Q / (pi D^2 / 4).
double piston_speed_for_flow(double flow_m3_s, double diameter_m);

class DemPressureModel : public PressureModel {
 public:
  // Options as above; UsageError for an unknown option or a value out of range.
  // Built from the tables of dem_table_names() (cases/dem_tables.hpp).
  static std::unique_ptr<PressureModel> make(const ModelOptions& options, const DataTables& tables);
  // The same with its own cache (tests; another folder).
  static std::unique_ptr<DemPressureModel> make_with_cache(const ModelOptions& options,
                                                           std::shared_ptr<const DemTables> tables,
                                                           std::shared_ptr<const DemResultCache> cache);
  DemPressureModel(PumpCaseSpec base, std::optional<double> end_time_s, std::shared_ptr<const DemResultCache> cache);

  std::string name() const override { return "dem"; }
  std::string summary() const override;
  PressureBreakdown predict(const Case& c) const override;

  // The pump case this model runs for a mix at a piston speed (after the refusals above).
  PumpCaseSpec case_spec(const std::string& mix_id, double piston_speed_m_s) const;
  // The pump case for a whole Case (its refusals as predict's), and its cache key.
  PumpCaseSpec spec_for_case(const Case& c) const;
  DemCacheKey cache_key(const Case& c) const;
  // Every run predict(c) needs: the horizontal stage's, and the whole case's when the circuit has
  // a bend or a rise.
  std::vector<DemCacheKey> cache_keys(const Case& c) const;
  // The whole case (horizontal, bend, vertical) this model runs for a circuit with bends or a rise.
  PumpCaseSpec whole_case_spec(const std::string& mix_id, double piston_speed_m_s) const;
  const DemResultCache& cache() const { return *cache_; }

 private:
  PumpCaseSpec base_;
  std::optional<double> end_time_s_;
  std::shared_ptr<const DemResultCache> cache_;
  bool cached_only_ = false;  // option cached_only=1: a missing result is refused, not run
  // The cached result of `spec`, or its run (with the one retry at a stiffer modulus), stored.
  DemResultCache::Outcome run_or_cached(const PumpCaseSpec& spec, const std::string& where) const;
};

}  // namespace pumpsim::dem
