#include "models/dem/cases/calibration.hpp"

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <stdexcept>

#include "models/dem/engine/simulation.hpp"
#include "src/core/errors.hpp"
#include "src/core/materials.hpp"
#include "src/core/units.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::dem {

CalibrationTest parse_calibration_test(const std::string& name) {
  if (name == "drop") return CalibrationTest::Drop;
  if (name == "roll") return CalibrationTest::Roll;
  if (name == "slide") return CalibrationTest::Slide;
  if (name == "cohesion") return CalibrationTest::Cohesion;
  throw std::invalid_argument(fmt::format("unknown calibration test '{}' (expected drop, roll, slide or cohesion)", name));
}

std::string calibration_test_name(CalibrationTest t) {
  switch (t) {
    case CalibrationTest::Drop: return "drop";
    case CalibrationTest::Roll: return "roll";
    case CalibrationTest::Slide: return "slide";
    case CalibrationTest::Cohesion: return "cohesion";
  }
  return "?";
}

namespace {
// The equipment's rows of the material table (the one source of the materials).
ElasticMaterial table_material(const DemTables& tables, const std::string& row, const char* name) {
  const Material& m = tables.elastic_material_row(row, fmt::format("the DEM's {}", name));
  return {name, m.density_kg_m3, 2 * *m.shear_modulus_Pa * (1 + *m.poisson_ratio), *m.poisson_ratio};
}
}  // namespace

ElasticMaterial paper_glass(const DemTables& tables) { return table_material(tables, "coarse_glass", "glass"); }
ElasticMaterial paper_fine_glass(const DemTables& tables) { return table_material(tables, "fine_glass", "fine glass"); }
ElasticMaterial paper_steel(const DemTables& tables) { return table_material(tables, "stainless_steel", "steel"); }

ElasticMaterial scaled_material(ElasticMaterial m, double modulus_scale, double density_kg_m3) {
  m.youngs_modulus_Pa *= modulus_scale;
  m.density_kg_m3 = density_kg_m3;
  return m;
}

namespace {

Simulation make_plate_sim(const CalibrationInput& in, bool cohesive) {
  MaterialSet mats;
  mats.phases = {in.particle};
  mats.walls = {in.plate};
  InteractionCoefficients c;
  c.restitution = in.restitution;
  c.static_friction = in.static_friction;
  c.rolling_friction = in.rolling_friction;
  c.surface_energy_J_m2 = cohesive ? in.surface_energy_J_m2 : 0.0;
  mats.set_pair(0, 0, c);
  mats.set_wall_pair(0, 0, c);
  ContactModel model;
  model.normal = cohesive ? NormalLaw::Jkr : NormalLaw::Hertz;
  model.rolling = RollingLaw::Cdt;
  SimulationConfig cfg;
  cfg.threads = in.threads;
  Simulation sim(mats, model, cfg);
  sim.add_wall(make_plane("plate", 0, {0, 0, 0}, {0, 0, 1}));
  return sim;
}

// Tilts the plate (turns gravity about y) at a constant rate and finds the angle at which the
// body starts to move downhill. Near onset the downhill acceleration grows linearly with time,
// so the displacement grows as (t - t0)^3: the time to reach 8 s1 is twice the time to reach s1
// from onset, which gives t0 = 2 t1 - t2 without the lag of a visible-motion threshold.
double critical_tilt_angle(Simulation& sim, double rate, double radius, long& steps) {
  const double g = units::gravity_m_s2;
  // Settle on the level plate.
  sim.initialize();
  const long settle = static_cast<long>(std::ceil(2e-3 / sim.time_step_s())) + 2000;
  for (long s = 0; s < settle; ++s) sim.step();
  const auto& p = sim.particles();
  const auto downhill = [&] {
    double x = 0, m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      x += p.position[i].x * p.mass[i];
      m += p.mass[i];
    }
    return x / m;
  };
  const double x0 = downhill();
  const double t0 = sim.time_s();
  // s1 well above the creep of CDT's chatter at rest (~ mu_r g dt / 0.4 per second of tilt).
  const double s1 = 0.05 * radius, s2 = 8 * s1;
  double t1 = -1;
  const double max_angle = units::deg_to_rad(80);
  while (true) {
    const double angle = rate * (sim.time_s() - t0);
    if (angle > max_angle) throw std::runtime_error("calibration: the body did not move before 80 degrees of tilt");
    sim.set_gravity({g * std::sin(angle), 0, -g * std::cos(angle)});
    sim.step();
    const double s = downhill() - x0;
    if (t1 < 0 && s > s1) t1 = sim.time_s() - t0;
    if (s > s2) {
      const double t2 = sim.time_s() - t0;
      steps = sim.step_count();
      return rate * (2 * t1 - t2);
    }
  }
}

}  // namespace

CalibrationResult run_calibration(const CalibrationInput& in) {
  const double r = in.diameter_m / 2;
  if (!(r > 0)) throw std::invalid_argument("calibration: the diameter must be > 0 m");
  CalibrationResult res;
  res.test = calibration_test_name(in.test);
  const double g = units::gravity_m_s2;
  switch (in.test) {
    case CalibrationTest::Drop: {
      res.parameter = "restitution";
      res.input = in.restitution;
      Simulation sim = make_plate_sim(in, false);
      sim.add_particle({0, 0, r + in.drop_height_m}, {}, r, 0);
      sim.initialize();
      // The Rayleigh step can be a large part of a fast impact: resolve the contact (Hertz
      // duration at the impact speed) by at least 200 steps.
      const double m = sim.particles().mass[0];
      const double v = std::sqrt(2 * g * in.drop_height_m);
      const double e_star = effective_youngs_modulus(in.particle, in.plate);
      const double delta_max = std::pow(15 * m * v * v / (16 * e_star * std::sqrt(r)), 0.4);
      const double contact_s = 2.94328 * delta_max / v;
      if (sim.time_step_s() > contact_s / 200) {
        SimulationConfig cfg = sim.config();
        cfg.time_step_s = contact_s / 200;
        Simulation fine(sim.materials(), sim.contact_model(), cfg);
        fine.add_wall(sim.walls()[0]);
        fine.add_particle({0, 0, r + in.drop_height_m}, {}, r, 0);
        fine.initialize();
        sim = std::move(fine);
      }
      bool touched = false;
      long guard = static_cast<long>(10 * std::sqrt(2 * in.drop_height_m / g) / sim.time_step_s());
      while (guard-- > 0) {
        sim.step();
        const double bottom = sim.particles().position[0].z - r;
        if (bottom < 0) touched = true;
        if (touched && bottom > 0) break;  // left the plate: ballistic from here
      }
      if (guard <= 0) throw std::runtime_error("drop: the sphere did not rebound");
      const auto& p = sim.particles();
      // Apex of the ballistic flight: h = z + v^2 / (2 g) above the plate.
      res.rebound_height_m = (p.position[0].z - r) + p.velocity[0].z * p.velocity[0].z / (2 * g);
      res.measured = std::sqrt(res.rebound_height_m / in.drop_height_m);  // eq. (1)
      res.time_step_s = sim.time_step_s();
      res.steps = sim.step_count();
      return res;
    }
    case CalibrationTest::Roll:
    case CalibrationTest::Cohesion: {
      const bool cohesive = in.test == CalibrationTest::Cohesion;
      res.parameter = cohesive ? "surface_energy_J_m2" : "rolling_friction";
      res.input = cohesive ? in.surface_energy_J_m2 : in.rolling_friction;
      Simulation sim = make_plate_sim(in, cohesive);
      sim.add_particle({0, 0, r}, {}, r, 0);
      const double angle = critical_tilt_angle(sim, in.tilt_rate_rad_s, r, res.steps);
      res.critical_angle_rad = angle;
      if (cohesive) {
        const double m = sim.particles().mass[0];
        res.measured = m * g * (std::sin(angle) - in.rolling_friction * std::cos(angle)) /
                       (1.5 * units::pi * r * in.rolling_friction);
      } else {
        res.measured = std::tan(angle);  // eq. (2)
      }
      res.time_step_s = sim.time_step_s();
      return res;
    }
    case CalibrationTest::Slide: {
      res.parameter = "static_friction";
      res.input = in.static_friction;
      Simulation sim = make_plate_sim(in, false);
      // Three touching spheres in an equilateral triangle on the plate, one pointing downhill.
      const double side = 2 * r, circ = side / std::sqrt(3.0);
      std::vector<std::size_t> members;
      for (int k = 0; k < 3; ++k) {
        const double a = 2 * units::pi * k / 3;
        members.push_back(sim.add_particle({circ * std::cos(a), circ * std::sin(a), r}, {}, r, 0));
      }
      sim.add_clump(members);
      const double angle = critical_tilt_angle(sim, in.tilt_rate_rad_s, r, res.steps);
      res.critical_angle_rad = angle;
      res.measured = std::tan(angle);  // eq. (3)
      res.time_step_s = sim.time_step_s();
      return res;
    }
  }
  return res;
}

}  // namespace pumpsim::dem
