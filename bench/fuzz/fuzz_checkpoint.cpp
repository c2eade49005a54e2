// libFuzzer target: bytes as the files of a DEM checkpoint. The first byte picks the reader:
// even, the engine's state file (Simulation::load); odd, checkpoint.json
// (read_checkpoint_manifest). Either the bytes are refused (InputError naming the file) or they
// load; a loaded state steps once without reading outside its arrays (ASan) or refuses to step.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "bench/fuzz/fuzz_checks.hpp"
#include "models/dem/engine/simulation.hpp"
#include "models/dem/engine/walls.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "src/core/errors.hpp"

using namespace pumpsim;

// With PUMPSIM_FUZZ_SEED_DIR set, writes seeds there: a small engine state (3 spheres in a tube,
// stepped so that its neighbour list and histories are filled) and a checkpoint manifest.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("PUMPSIM_FUZZ_SEED_DIR");
  if (!dir) return 0;
  dem::MaterialSet m;
  m.phases = {{"glass", 2500, 5e7, 0.25}};
  m.walls = {{"steel", 7750, 2e11, 0.3}};
  const dem::InteractionCoefficients c{0.3, 0.18, 0.08, 0, 5e4};
  m.set_pair(0, 0, c);
  m.set_wall_pair(0, 0, c);
  dem::Simulation sim(m, dem::ContactModel{}, dem::SimulationConfig{});
  sim.add_wall(dem::make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
  for (int i = 0; i < 3; ++i) sim.add_particle({0.0061 * i, 0, 0.0031}, {}, 0.003, 0);
  sim.initialize();
  sim.run(20);
  const std::string state = std::string(dir) + "/state.bin.tmp";
  sim.save(state);
  std::FILE* in = std::fopen(state.c_str(), "rb");
  std::FILE* out = std::fopen((std::string(dir) + "/seed_state").c_str(), "wb");
  if (in && out) {
    std::fputc(0, out);
    for (int ch; (ch = std::fgetc(in)) != EOF;) std::fputc(ch, out);
  }
  if (in) std::fclose(in);
  if (out) std::fclose(out);
  std::remove(state.c_str());
  if (std::FILE* f = std::fopen((std::string(dir) + "/seed_manifest").c_str(), "wb")) {
    std::fputs("\001{\"format\": \"pumpsim-dem-checkpoint-2\", \"command\": [\"dem\", \"pump\"], \"step\": 3, "
               "\"time_s\": 0.1, \"wall_seconds\": 1, \"reason\": \"SIGINT\", \"simulation_file\": \"state.bin\", "
               "\"case_file\": \"state.bin\", \"working_directory\": \"/tmp\", \"simulation_checksum\": \"0\", "
               "\"case_checksum\": \"0\", \"identity\": {\"case\": \"dem pump\", \"mix\": \"B1\", \"case_key\": \"0\", "
               "\"particles\": 3}, \"manifest_checksum\": \"0\"}", f);
    std::fclose(f);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::string folder = "/tmp/pumpsim_fuzz_checkpoint_" + std::to_string(::getpid());
  std::filesystem::create_directories(folder);
  const bool manifest = data[0] & 1;
  const std::string path = folder + (manifest ? "/checkpoint.json" : "/state.bin");
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    if (manifest) {
      const dem::CheckpointManifest m = dem::read_checkpoint_manifest(folder);
      fuzz::require(m.command.size() >= 2, "an accepted manifest has a command");
    } else {
      dem::Simulation sim = dem::Simulation::load(path);
      if (sim.particles().size() <= 64) {  // a small state also steps (a large one would time out)
        try {
          sim.step();
        } catch (const std::runtime_error&) {  // unstable, or a law it refuses: not a crash
        } catch (const std::invalid_argument&) {
        }
      }
    }
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics())
      fuzz::require(d.file.rfind(folder, 0) == 0, "a refused checkpoint file is named", e.what());
  } catch (const std::invalid_argument&) {  // a contact model or config the engine refuses
  }
  return 0;
}
