// `pumpsim mix volumes`: the Excess Paste Theory (eqs. 4-12) of a mix, the paste layer that
// satisfies eq. (8) next to what the printed eq. (10) gives, the CAP sizes, the particle counts
// of a plug, and how it all moves with the packing density zeta.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

namespace {

using namespace pumpsim::dem;

struct MixOptions {
  std::optional<double> zeta;
  PasteDefinition paste = PasteDefinition::CementPaste;
  LayerModel layer = LayerModel::Proportional;
  double mp_diameter_m = 0.004;
  double concrete_volume_m3 = 0;
  double solid_fraction = kDefaultPlugSolidFraction;
};

std::string layer_text(const ExcessPasteResult& r) {
  return r.layer_model == LayerModel::Proportional ? fmt::format("phi_pex = {:.4f}", r.phi_pex)
                                                   : fmt::format("delta = {:.3f} mm",
                                                                 units::m_to_mm(r.uniform_delta_m));
}

void print_one_mix(const MixInputs& in, const MixOptions& o) {
  const ExcessPasteResult r = excess_paste_of(in, o.zeta, o.paste, o.layer);
  const MixVolumes& v = r.volumes;
  fmt::print("Mix {}: Excess Paste Theory (Hao et al. 2021, eqs. 4-12)\n\n", in.mix.id);
  fmt::print(
      "Absolute volumes of the Table 4 batch: {:.4f} m3 ({:+.1f} % from 1 m3). Assumed: V_t = that sum (no\n"
      "air); the volumes below are fractions of the concrete's volume.\n",
      v.absolute_total_m3, 100.0 * (v.absolute_total_m3 - 1.0));
  fmt::print("  coarse aggregate {:.4f}   fine aggregate {:.4f}   cement paste {:.4f}\n",
             v.coarse_aggregate, v.fine_aggregate, v.cement_paste);
  fmt::print("  concrete density {:.1f} kg/m3\n\n", v.concrete_density_kg_m3);
  const bool default_zeta = !o.zeta.has_value();
  fmt::print("zeta (eq. 4) = {:.4f}{}\n", r.zeta,
             default_zeta ? fmt::format("  [{}; polydispersity {:.3f}, skewness {:.3f}]",
                                        in.default_packing.source,
                                        in.default_packing.polydispersity,
                                        in.default_packing.skewness)
                          : std::string("  [given by --zeta]"));
  fmt::print("paste = {} (assumed; --paste mortar takes the whole mortar)\n\n", to_string(r.paste_definition));
  fmt::print("  V_a  (eq. 7)  {:.4f}\n  V_p           {:.4f}\n  V_pv (eq. 5)  {:.4f}\n"
             "  V_pex (eq. 6) {:.4f}\n  V_c  (eq. 11) {:.4f}   CAP, density {:.1f} kg/m3\n"
             "  V_m  (eq. 12) {:.4f}   MP, density {:.1f} kg/m3\n\n",
             r.V_a, r.V_p, r.V_pv, r.V_pex, r.V_c, r.cap_density_kg_m3, r.V_m, r.mp_density_kg_m3);

  fmt::print("Paste layer ({} model):\n", to_string(r.layer_model));
  fmt::print("  satisfying eq. (8) by root finding: {}   (eq. 8 residual {:.1e})\n", layer_text(r),
             r.eq8_residual_solution);
  fmt::print("  closed form for eqs. (8)-(9): phi_pex = cbrt(1 + V_pex/V_a) - 1 = {:.4f}\n",
             phi_pex_satisfying_eq8(r.V_pex, r.V_a));
  fmt::print("  eq. (10) as printed, 1 - cbrt(1 - V_p/V_a) = {:.4f}{}: with eq. (9) it puts\n"
             "    {:+.1f} % of V_pex into the layers (eq. 8 not satisfied)\n",
             r.phi_pex_eq10_printed, r.V_p > r.V_a ? " (V_p > V_a: cube root of a negative)" : "",
             100.0 * r.eq8_residual_eq10_printed);
  fmt::print("  eq. (10) with V_pex for V_p: {:.4f}\n\n", r.phi_pex_eq10_with_excess);

  const auto classes = particle_classes(r, o.mp_diameter_m);
  const double solid = o.concrete_volume_m3 * o.solid_fraction;
  const auto counts = particle_counts(classes, solid);
  fmt::print("Particles for {:.3f} L of concrete at solid fraction {:.2f} (assumed: the plug's packing):\n",
             o.concrete_volume_m3 * 1e3, o.solid_fraction);
  fmt::print("  {:<5} {:>10} {:>10} {:>12} {:>8}\n", "kind", "core_mm", "DEM_mm", "density", "count");
  long total = 0;
  for (size_t i = 0; i < classes.size(); ++i) {
    fmt::print("  {:<5} {:>10.2f} {:>10.3f} {:>12.1f} {:>8}\n", to_string(classes[i].kind),
               units::m_to_mm(classes[i].core_diameter_m), units::m_to_mm(classes[i].diameter_m),
               classes[i].density_kg_m3, counts[i]);
    total += counts[i];
  }
  fmt::print("  total {} particles; number-mean diameter {:.2f} mm\n\n", total,
             units::m_to_mm(number_mean_diameter_m(classes, counts)));

  fmt::print("Sensitivity to zeta ({} paste, {} layer):\n", to_string(o.paste), to_string(o.layer));
  fmt::print("  {:>6} {:>8} {:>8} {:>8} {:>8} {:>10} {:>12} {:>12}\n", "zeta", "V_pv", "V_pex",
             "V_c", "V_m", "layer", "CAP16_mm", "eq10_phi");
  std::vector<double> zetas = {0.58, 0.60, 0.62, 0.64, 0.66, 0.68, 0.70};
  zetas.push_back(in.default_packing.zeta);
  std::sort(zetas.begin(), zetas.end());
  for (double z : zetas) {
    try {
      const auto s = excess_paste(in.volumes, in.coarse_grading, z, o.paste, o.layer);
      fmt::print("  {:>6.3f} {:>8.4f} {:>8.4f} {:>8.4f} {:>8.4f} {:>10.4f} {:>12.3f} {:>12.4f}{}\n", z,
                 s.V_pv, s.V_pex, s.V_c, s.V_m,
                 s.layer_model == LayerModel::Proportional ? s.phi_pex
                                                           : units::m_to_mm(s.uniform_delta_m),
                 units::m_to_mm(s.cap_diameters_m.back()), s.phi_pex_eq10_printed,
                 std::abs(z - in.default_packing.zeta) < 1e-12 ? "  <- default" : "");
    } catch (const InfeasibleError&) {
      fmt::print("  {:>6.3f} {:>8.4f}  no excess paste: V_pv > V_p\n", z,
                 void_paste_volume_eq5(in.volumes.coarse_aggregate, z));
    }
  }
  fmt::print("  (layer: phi_pex for the proportional model, delta in mm for the uniform one)\n");
}

void print_all_mixes(const dem::DemTables& tables, const MixOptions& o) {
  fmt::print("Excess Paste Theory for every mix ({} paste, {} layer, zeta {}):\n", to_string(o.paste),
             to_string(o.layer), o.zeta ? fmt::format("{:.3f}", *o.zeta) : std::string("default"));
  fmt::print("{:<4} {:>8} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>9} {:>9}\n", "mix", "abs_m3", "V_a",
             "V_p", "V_pv", "V_pex", "V_c", "V_m", "layer", "eq10_phi");
  for (const auto& mix : tables.mixes) {
    const MixInputs in = tables.mix_inputs(mix.id);
    try {
      const auto r = excess_paste_of(in, o.zeta, o.paste, o.layer);
      fmt::print("{:<4} {:>8.4f} {:>7.4f} {:>7.4f} {:>7.4f} {:>7.4f} {:>7.4f} {:>7.4f} {:>9.4f} {:>9.4f}\n",
                 mix.id, r.volumes.absolute_total_m3, r.V_a, r.V_p, r.V_pv, r.V_pex, r.V_c, r.V_m,
                 r.layer_model == LayerModel::Proportional ? r.phi_pex
                                                           : units::m_to_mm(r.uniform_delta_m),
                 r.phi_pex_eq10_printed);
    } catch (const InfeasibleError& e) {
      fmt::print("{:<4} {}\n", mix.id, e.what());
    }
  }
}

}  // namespace

int cmd_mix(const Args& args) {
  const std::string usage = "pumpsim mix volumes --mix ID [options]";
  const std::string description =
      "Turns a mix of data/mixes.csv into the two DEM phases of Hao et al. (2021) by the Excess\n"
      "Paste Theory (eqs. 4-12): coarse-aggregate particles (CAP: aggregate + excess-paste layer)\n"
      "and mortar particles (MP, uniform spheres). Shows the layer that satisfies eq. (8) and what\n"
      "the printed eq. (10) gives, the CAP sizes of the Table 2 grading, the particle counts of a\n"
      "plug, and a sensitivity table in the packing density zeta (not given by the paper).";
  const std::string examples =
      "  pumpsim mix volumes --mix B1\n"
      "  pumpsim mix volumes --mix B1 --zeta 0.64 --layer uniform\n"
      "  pumpsim mix volumes --mix all";
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    fmt::print("usage: {}\n\n{}\n\nsubcommands:\n  volumes    the EPT volumes, layer and particles\n\n"
               "examples:\n{}\n(see `pumpsim mix volumes --help` for options)\n",
               usage, description, examples);
    return args.empty() ? kExitUsage : kExitOk;
  }
  if (args[0] != "volumes")
    throw UsageError(fmt::format("unknown subcommand '{}'; expected: volumes", args[0]));

  po::options_description options("options");
  options.add_options()
      ("mix", po::value<std::string>()->required(), "mix id of data/mixes.csv (A1..C3), or all")
      ("zeta", po::value<std::string>(),
       "packing density of the compacted coarse aggregate, eq. (4) (default: random close "
       "packing of the Table 2 grading, Desmond & Weeks 2014)")
      ("paste", po::value<std::string>()->default_value("cement-paste"),
       "what the Excess Paste Theory calls paste: cement-paste (water, binders, admixture) or "
       "mortar (cement paste + fine aggregate)")
      ("layer", po::value<std::string>()->default_value("proportional"),
       "paste layer: proportional to the radius (eq. 9) or uniform (one thickness, eq. 8)")
      ("mp-diameter-mm", po::value<std::string>()->default_value("4"),
       "mortar-particle diameter (the paper: 4 mm)")
      ("plug-length-m", po::value<std::string>()->default_value("0.935"),
       "length of the concrete plug the counts are for (section 3.4.2: 935 mm)")
      ("pipe-diameter-mm", po::value<std::string>()->default_value("100"), "inner pipe diameter")
      ("solid-fraction", po::value<std::string>()->default_value(fmt::format("{}", kDefaultPlugSolidFraction)),
       "share of the plug's volume the particles fill (assumed packing of the generated plug)");
  add_dem_table_options(options, /*contacts=*/false);
  po::variables_map vm;
  const Args rest(args.begin() + 1, args.end());
  if (!parse_args(rest, options, vm, usage, description, examples)) return kExitOk;

  MixOptions o;
  o.zeta = optional_quantity(vm, "zeta", "", 0.3, 1.0);
  o.paste = paste_definition_from_string(vm["paste"].as<std::string>());
  o.layer = layer_model_from_string(vm["layer"].as<std::string>());
  o.mp_diameter_m = units::mm_to_m(quantity(vm, "mp-diameter-mm", "mm", 0.1, 50));
  const double length = quantity(vm, "plug-length-m", "m", 1e-3, 100);
  const double diameter = units::mm_to_m(quantity(vm, "pipe-diameter-mm", "mm", 1, 2000));
  o.concrete_volume_m3 = units::pi * 0.25 * diameter * diameter * length;
  o.solid_fraction = quantity(vm, "solid-fraction", "", 0.05, 0.74);

  const std::string mix_id = vm["mix"].as<std::string>();
  const auto tables = dem_tables(vm);
  if (mix_id == "all") print_all_mixes(*tables, o);
  else print_one_mix(tables->mix_inputs(mix_id), o);
  return kExitOk;
}

}  // namespace pumpsim::cli
