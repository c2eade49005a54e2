#include "models/analytical/friction_model.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "src/core/errors.hpp"

namespace pumpsim {

namespace {
// The ModelOptions names CircuitOptions reads.
std::vector<std::string> circuit_option_names() { return {"bend_equivalent_length", "density_kg_m3"}; }
}  // namespace

CircuitOptions circuit_options_from(const std::string& model, const ModelOptions& options,
                                    std::vector<std::string> own) {
  for (auto& name : circuit_option_names()) own.push_back(name);
  require_known_options(model, options, own);
  CircuitOptions out;
  if (auto it = options.find("bend_equivalent_length"); it != options.end()) {
    if (it->second != 0.0 && it->second != 1.0)
      throw UsageError(fmt::format("model '{}': option bend_equivalent_length must be 0 (conversion "
                                   "table) or 1 (equivalent length), got {}", model, it->second));
    if (it->second == 1.0) out.bend_method = circuit_terms::BendMethod::EquivalentLength;
  }
  if (auto it = options.find("density_kg_m3"); it != options.end()) {
    if (!(it->second > 0))
      throw UsageError(fmt::format("model '{}': option density_kg_m3 must be positive, got {}", model,
                                   it->second));
    out.density_kg_m3 = it->second;
  }
  return out;
}

PressureBreakdown FrictionModel::predict(const Case& c) const {
  if (!(c.operating.flow_m3_s > 0))
    throw UsageError(fmt::format("model '{}', case '{}': the flow must be positive, got {} m3/s",
                                 name(), c.id, c.operating.flow_m3_s));
  if (c.circuit.sections.empty())
    throw UsageError(fmt::format("model '{}', case '{}': the circuit has no sections", name(), c.id));

  PressureBreakdown out;
  out.model = name();
  const bool rises = [&] {
    for (const auto& s : c.circuit.sections)
      if (s.rise_m != 0) return true;
    return false;
  }();
  double density = circuit_terms::kAssumedDensity_kg_m3;
  if (c.concrete.density_kg_m3) {
    density = *c.concrete.density_kg_m3;
  } else if (circuit_.density_kg_m3) {
    density = *circuit_.density_kg_m3;
  } else if (rises) {
    out.warnings.push_back(fmt::format(
        "no concrete density given: the lift rho g h uses an assumed {} kg/m3", density));
  }

  for (const auto& section : c.circuit.sections) {
    if (!(section.diameter_m > 0) || !(section.length_m > 0))
      throw UsageError(fmt::format("model '{}', case '{}': section '{}' needs a positive diameter and "
                                   "length", name(), c.id, section.label));
    const StraightLoss loss = straight_loss(c.concrete, section.diameter_m, c.operating.flow_m3_s);
    SectionResult r;
    r.kind = section.kind;
    r.label = section.label;
    r.length_m = section.length_m;
    r.rise_m = section.rise_m;
    r.friction_Pa = loss.loss_Pa_per_m * section.length_m;
    r.lift_Pa = circuit_terms::lift_pressure_Pa(density, section.rise_m);
    if (section.is_bend()) {
      if (circuit_.bend_method == circuit_terms::BendMethod::ConversionTable) {
        r.bend_Pa = circuit_terms::bend_loss_conversion_table_Pa(section.bend_angle_rad);
        r.fixed_extra = true;
      } else {
        const double equivalent =
            circuit_terms::bend_equivalent_length_m(section.bend_angle_rad, section.bend_radius_m);
        // The bend counts as `equivalent` metres of straight pipe in place of its own arc.
        r.bend_Pa = std::max(0.0, equivalent - section.length_m) * loss.loss_Pa_per_m;
      }
      r.notes.push_back(fmt::format("bend term: {}", circuit_terms::to_string(circuit_.bend_method)));
    } else if (section.kind == SectionKind::Hose) {
      const double equivalent = circuit_terms::hose_equivalent_length_m(section.length_m);
      r.fitting_Pa = std::max(0.0, equivalent - section.length_m) * loss.loss_Pa_per_m;
      r.notes.push_back(fmt::format("rubber hose: counts as {:.1f} m of pipe (JGJ/T 10 conversion table: 20 m "
                                    "per 5-8 m hose; assumed)", equivalent));
    } else if (section.kind == SectionKind::Reducer) {
      const double equivalent =
          circuit_terms::reducer_equivalent_length_m(section.diameter_in_m, section.diameter_m);
      r.fitting_Pa = std::max(0.0, equivalent - section.length_m) * loss.loss_Pa_per_m;
      r.notes.push_back(fmt::format("reducer {:.0f} -> {:.0f} mm: counts as {:.1f} m of {:.0f} mm pipe (JGJ/T 10 "
                                    "conversion table, 16 / 8 / 4 m per 25 mm step; assumed)",
                                    units::m_to_mm(section.diameter_in_m), units::m_to_mm(section.diameter_m),
                                    equivalent, units::m_to_mm(section.diameter_m)));
    } else if (section.kind == SectionKind::Valve) {
      r.fitting_Pa = circuit_terms::kValveLoss_Pa;
      r.fixed_extra = true;
      r.notes.push_back("valve: 0.80 MPa (JGJ/T 10 pressure table, per shut-off valve; assumed)");
    }
    r.regime = loss.regime;
    r.velocity_m_s = loss.velocity_m_s;
    // Force balance on a straight plug: tau_w = (R / 2) dP/dL.
    r.wall_shear_stress_Pa = 0.5 * section.radius_m() * loss.loss_Pa_per_m;
    for (const auto& note : loss.notes) {
      r.notes.push_back(note);
      const std::string warning = fmt::format("{}: {}", section.label, note);
      out.warnings.push_back(warning);
    }
    out.sections.push_back(std::move(r));
  }
  out.finalize();
  return out;
}

}  // namespace pumpsim
