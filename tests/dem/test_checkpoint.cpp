// Checkpoints (models/dem/output/checkpoint.hpp) on a small bed of spheres in a tube: a run stopped at a
// chosen step (or by SIGINT) and resumed from its checkpoint ends bit for bit where the
// uninterrupted run ends, the observers' state included; a damaged or half-written checkpoint
// never replaces the last good one.
#include <catch2/catch.hpp>
#include <functional>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <pthread.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "models/dem/engine/simulation.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "models/dem/output/progress.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"

#include "tests/dem/test_checkpoint_compare.hpp"

using namespace pumpsim;
using output_compare::scratch_name;
using namespace pumpsim::dem;

namespace {

MaterialSet bed_materials() {
  MaterialSet m;
  m.phases = {{"glass", 2500, 5e7, 0.25}, {"mortar", 2200, 2e7, 0.3}};
  m.walls = {{"steel", 7750, 2e11, 0.3}};
  const InteractionCoefficients c{0.3, 0.18, 0.08, 0, 5e4};
  m.set_pair(0, 0, c);
  m.set_pair(0, 1, c);
  m.set_pair(1, 1, c);
  m.set_wall_pair(0, 0, c);
  m.set_wall_pair(1, 0, c);
  return m;
}

// 120 spheres of 3-4 mm radius dropped into a 30 mm tube; the largest one is particle 0.
Simulation small_bed(int threads) {
  SimulationConfig cfg;
  cfg.threads = threads;
  ContactModel model;
  model.rolling = RollingLaw::Cdt;
  model.cohesion = CohesionLaw::Sjkr;
  Simulation sim(bed_materials(), model, cfg);
  sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
  sim.add_wall(make_cylinder("tube", 0, {0, 0, 0}, {0, 0, 1}, 0.03, 0.0));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int placed = 0;
  for (int k = 0; placed < 120; ++k)
    for (int i = -3; i <= 3 && placed < 120; ++i)
      for (int j = -3; j <= 3 && placed < 120; ++j) {
        if (i * i + j * j > 9) continue;
        const double r = placed == 0 ? 0.0040 : 0.0030 + 0.0005 * u(rng);
        sim.add_particle({i * 0.0082 + 1e-4 * u(rng), j * 0.0082 + 1e-4 * u(rng), 0.005 + k * 0.0082}, {}, r,
                         placed % 2);
        ++placed;
      }
  sim.initialize();
  return sim;
}

// An observer with accumulated state: a running sum of the height of the centre of mass, every
// `every` steps (which it says it reads: between the others run_steps may give a step's second
// half-kick and the next one's first in one pass).
class HeightSum : public Observer {
 public:
  explicit HeightSum(std::int64_t every_steps = 1) : every(every_steps) {}
  void on_step(const Simulation& sim) override {
    if (sim.step_count() % every != 0) return;
    double z = 0;
    for (const auto& x : sim.particles().position) z += x.z;
    sum += z;
    ++samples;
  }
  bool reads_particles_after(std::int64_t step) const override { return step % every == 0; }
  std::int64_t every;
  double sum = 0;
  std::int64_t samples = 0;
  void save(StateWriter& w) const {
    w.pod(sum);
    w.pod(samples);
  }
  void load(StateReader& r) {
    sum = r.pod<double>();
    samples = r.pod<std::int64_t>();
  }
};

template <class T> bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0);
}

bool same_particles(const Simulation& a, const Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  return same_bytes(pa.position, pb.position) && same_bytes(pa.velocity, pb.velocity) &&
         same_bytes(pa.angular_velocity, pb.angular_velocity) && same_bytes(pa.force, pb.force) &&
         same_bytes(pa.id, pb.id) && a.time_s() == b.time_s() && a.step_count() == b.step_count();
}

std::string fresh_folder(const std::string& name) {
  const std::string dir = scratch_name(name);
  std::filesystem::remove_all(dir);
  return dir;
}

CheckpointOptions options_for(const std::string& dir) {
  CheckpointOptions o;
  o.out_dir = dir;
  o.interval_s = 3600;
  o.command = {"dem", "pump", "--out", dir};
  return o;
}

// The bed run to `steps`: uninterrupted, or stopped at `stop` and resumed from the checkpoint.
struct Outcome {
  Simulation sim;
  HeightSum observer;
};

// A new process resuming the bed from the checkpoint in dir: a fresh set-up, then the saved state in
// its place, run to `steps`.
Outcome resume_bed(int threads, std::int64_t steps, const std::string& dir, std::int64_t every) {
  Outcome r{small_bed(threads), HeightSum(every)};
  CheckpointOptions opt = options_for(dir);
  opt.resume = true;
  RunControl control(opt);
  r.sim = control.load_simulation();
  StateReader saved = control.case_state();
  r.observer.load(saved);
  saved.expect_end();
  std::vector<Observer*> resumed = {&r.observer};
  run_steps(r.sim, steps, resumed, control, [&](StateWriter& w) { r.observer.save(w); });
  control.finished();
  return r;
}

Outcome run_bed(int threads, std::int64_t steps, std::int64_t stop, const std::string& dir, std::int64_t every = 1) {
  Outcome o{small_bed(threads), HeightSum(every)};
  std::vector<Observer*> observers = {&o.observer};
  const auto save = [&](StateWriter& w) { o.observer.save(w); };
  if (stop < 0) {
    RunControl none;
    run_steps(o.sim, steps, observers, none, save);
    return o;
  }
  {
    CheckpointOptions opt = options_for(dir);
    opt.stop_at_step = stop;
    RunControl control(opt);
    REQUIRE_THROWS_AS(run_steps(o.sim, steps, observers, control, save), InterruptedError);
  }
  return resume_bed(threads, steps, dir, every);
}

}  // namespace

TEST_CASE("Checkpoint: a run stopped at a chosen step and resumed ends bit for bit as the uninterrupted one",
          "[dem][checkpoint]") {
  const std::string dir = fresh_folder("bed");
  for (int threads : {1, 2}) {
    const Outcome straight = run_bed(threads, 900, -1, dir);
    const Outcome resumed = run_bed(threads, 900, 377, dir);
    CHECK(resumed.sim.step_count() == 900);
    CHECK(same_particles(straight.sim, resumed.sim));
    CHECK(resumed.observer.samples == straight.observer.samples);
    CHECK(resumed.observer.sum == straight.observer.sum);  // exactly: the same additions in the same order
    CHECK_FALSE(std::filesystem::exists(checkpoint_folder(dir)));  // finished() removed it
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint: run_steps with an observer reading every 7th step gives step by step's bits, stopped and resumed too",
          "[dem][checkpoint]") {
  // Between the observer's steps run_steps takes a step's second half-kick and the next one's first
  // in one pass; the step before the stop step (377, not a multiple of 7) leaves the particles at
  // the full step for its checkpoint.
  const std::string dir = fresh_folder("sparse");
  for (int threads : {1, 2}) {
    Simulation one_by_one = small_bed(threads);
    HeightSum reference(7);
    for (int s = 0; s < 900; ++s) {
      one_by_one.step();
      reference.on_step(one_by_one);
    }
    const Outcome straight = run_bed(threads, 900, -1, dir, 7);
    const Outcome resumed = run_bed(threads, 900, 377, dir, 7);
    CAPTURE(threads);
    CHECK(same_particles(straight.sim, one_by_one));
    CHECK(straight.observer.sum == reference.sum);
    CHECK(straight.observer.samples == 900 / 7);
    CHECK(same_particles(resumed.sim, one_by_one));
    CHECK(resumed.observer.sum == reference.sum);
  }
  std::filesystem::remove_all(dir);
}

// Raises SIGINT (to this thread: the handler only sets the flag) after the step it is given.
class SignalAt : public Observer {
 public:
  explicit SignalAt(std::int64_t at_step) : at(at_step) {}
  void on_step(const Simulation& sim) override {
    if (sim.step_count() == at) {
      was_half_step_on = sim.half_step_on();
      pthread_kill(pthread_self(), SIGINT);
    }
  }
  bool reads_particles_after(std::int64_t) const override { return false; }
  std::int64_t at;
  bool was_half_step_on = false;
};

TEST_CASE("Checkpoint: a signal during a step that left the particles half a step on is taken after the next step",
          "[dem][checkpoint]") {
  const std::string dir = fresh_folder("deferred");
  Simulation straight = small_bed(1);
  HeightSum reference(7);
  for (int s = 0; s < 300; ++s) {
    straight.step();
    reference.on_step(straight);
  }
  Outcome o{small_bed(1), HeightSum(7)};
  // 150 and 151 are no multiples of 7 (nor of the stability check's 100): step 150 takes step 151's
  // first half-kick.
  SignalAt signal(150);
  {
    RunControl control(options_for(dir));
    std::vector<Observer*> observers = {&o.observer, &signal};
    REQUIRE_THROWS_AS(run_steps(o.sim, 300, observers, control, [&](StateWriter& w) { o.observer.save(w); }),
                      InterruptedError);
  }
  CHECK(signal.was_half_step_on);
  const CheckpointManifest m = read_checkpoint_manifest(checkpoint_folder(dir));
  CHECK(m.reason == "SIGINT");
  CHECK(m.step == 151);  // one step later, at a full step
  const Outcome r = resume_bed(1, 300, dir, 7);
  CHECK(same_particles(r.sim, straight));
  CHECK(r.observer.sum == reference.sum);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint: the engine state keeps its neighbour-search scales after the largest sphere is removed",
          "[dem][checkpoint]") {
  // initialize() on load would take the skin from the largest sphere left; the run had it from the
  // largest sphere it ever had (state format 2 saves it). Removing particle 0 (the only 8 mm one)
  // must not change the continuation.
  Simulation straight = small_bed(1);
  straight.run(300);
  straight.remove_particles([](std::size_t i) { return i != 0; });
  Simulation saved = small_bed(1);
  saved.run(300);
  saved.remove_particles([](std::size_t i) { return i != 0; });
  const std::string path = scratch_name("removed.bin");
  saved.save(path);
  Simulation loaded = Simulation::load(path);
  std::filesystem::remove(path);
  straight.run(600);
  loaded.run(600);
  CHECK(same_particles(straight, loaded));
}

TEST_CASE("Checkpoint: SIGINT between steps writes a checkpoint and stops with how to resume", "[dem][checkpoint]") {
  const std::string dir = fresh_folder("signal");
  Simulation sim = small_bed(1);
  struct sigaction before {};
  sigaction(SIGINT, nullptr, &before);
  {
    RunControl control(options_for(dir));
    sim.run(10);
    control.between_steps(sim, nullptr);  // nothing due
    CHECK_FALSE(std::filesystem::exists(checkpoint_folder(dir)));
    pthread_kill(pthread_self(), SIGINT);  // to this thread; the handler only sets the flag
    CHECK(pending_stop_signal() == SIGINT);
    try {
      control.between_steps(sim, [](StateWriter& w) { w.pod(42.0); });
      FAIL("no InterruptedError");
    } catch (const InterruptedError& e) {
      const std::string message = e.what();
      CHECK(message.find("stopped by SIGINT at step 10") != std::string::npos);
      CHECK(message.find("resume with: pumpsim dem resume " + dir) != std::string::npos);
    }
  }
  const CheckpointManifest m = read_checkpoint_manifest(checkpoint_folder(dir));
  CHECK(m.step == 10);
  CHECK(m.reason == "SIGINT");
  CHECK(m.command == std::vector<std::string>{"dem", "pump", "--out", dir});
  CHECK(std::filesystem::exists(join_path(checkpoint_folder(dir), "simulation-000000000010.bin")));
  // After the control is gone the disposition it found is back.
  struct sigaction now {};
  sigaction(SIGINT, nullptr, &now);
  CHECK(now.sa_handler == before.sa_handler);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint: a write killed half-way leaves the previous checkpoint whole, and the next one tidies up",
          "[dem][checkpoint]") {
  const std::string dir = fresh_folder("atomic");
  Simulation sim = small_bed(1);
  RunControl control(options_for(dir));
  sim.run(20);
  control.write_checkpoint(sim, [](StateWriter& w) { w.pod(1.5); }, "interval");
  // What a kill during the next write leaves: a temporary of the new state, and a new simulation
  // file that the manifest does not name yet.
  const std::string folder = checkpoint_folder(dir);
  write_file_atomic(join_path(folder, "simulation-000000000030.bin"), "half");
  write_file_atomic(join_path(folder, "checkpoint.json.tmp-1-0"), "{\"format\":");
  {
    CheckpointOptions opt = options_for(dir);
    opt.resume = true;
    RunControl resume(opt);
    CHECK(resume.resumed_at_step() == 20);
    const Simulation back = resume.load_simulation();
    CHECK(same_particles(back, sim));
    StateReader state = resume.case_state();
    CHECK(state.pod<double>() == 1.5);
    state.expect_end();
  }
  sim.run(15);
  control.write_checkpoint(sim, [](StateWriter& w) { w.pod(2.5); }, "interval");
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"case-000000000035.bin", "checkpoint.json", "simulation-000000000035.bin"});
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint: a missing or damaged checkpoint is refused naming the file", "[dem][checkpoint]") {
  const std::string dir = fresh_folder("damaged");
  CheckpointOptions opt = options_for(dir);
  opt.resume = true;
  CHECK_THROWS_WITH(RunControl(opt), Catch::Contains("checkpoint.json") && Catch::Contains("nothing to resume"));
  Simulation sim = small_bed(1);
  {
    RunControl control(options_for(dir));
    control.write_checkpoint(sim, [](StateWriter& w) { w.pod(std::int64_t{7}); }, "interval");
  }
  const std::string folder = checkpoint_folder(dir);
  write_file_atomic(join_path(folder, "case-000000000000.bin"), "abc");  // 3 bytes, not 8
  CHECK_THROWS_WITH(RunControl(opt), Catch::Contains("case-000000000000.bin") && Catch::Contains("checksum"));
  StateReader state(std::string("abc"), "case.bin");
  CHECK_THROWS_AS(state.pod<std::int64_t>(), InputError);
  write_file_atomic(join_path(folder, "checkpoint.json"), "{\"format\": \"pumpsim-dem-checkpoint-1\"}");
  CHECK_THROWS_WITH(RunControl(opt), Catch::Contains("pumpsim-dem-checkpoint-2") && Catch::Contains("another pumpsim version"));
  write_file_atomic(join_path(folder, "checkpoint.json"), "{\"format\": \"pumpsim-dem-checkpoint-2\"}");
  CHECK_THROWS_WITH(RunControl(opt), Catch::Contains("expected the fields of a pumpsim checkpoint"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint: state bytes round-trip values, vectors and strings", "[dem][checkpoint]") {
  StateWriter w;
  w.pod(3.25);
  w.vec(std::vector<int>{1, 2, 3});
  w.str("mix B1");
  w.strings({"a", "", "note"});
  StateReader r(w.bytes(), "test");
  CHECK(r.pod<double>() == 3.25);
  std::vector<int> v;
  r.vec(v);
  CHECK(v == std::vector<int>{1, 2, 3});
  CHECK(r.str() == "mix B1");
  CHECK(r.strings() == std::vector<std::string>{"a", "", "note"});
  r.expect_end();
  StateReader short_read(w.bytes().substr(0, 10), "short");
  CHECK(short_read.pod<double>() == 3.25);
  std::vector<int> cut;
  CHECK_THROWS_WITH(short_read.vec(cut), Catch::Contains("short") && Catch::Contains("truncated"));
}

TEST_CASE("Checkpoint: with an interval, a checkpoint is written between steps once the wall time has passed",
          "[dem][checkpoint]") {
  const std::string dir = fresh_folder("interval");
  Simulation sim = small_bed(1);
  CheckpointOptions opt = options_for(dir);
  opt.interval_s = 1e-9;  // due before every step
  RunControl control(opt);
  HeightSum observer;
  std::vector<Observer*> observers = {&observer};
  run_steps(sim, 5, observers, control, [&](StateWriter& w) { observer.save(w); });
  const CheckpointManifest m = read_checkpoint_manifest(checkpoint_folder(dir));
  CHECK(m.reason == "interval");
  CHECK(m.step == 4);  // the last one, before the fifth step
  control.finished();
  CHECK_FALSE(std::filesystem::exists(checkpoint_folder(dir)));
  // Off (interval 0, no stop step): no checkpoint, no signal handler.
  CheckpointOptions off = options_for(dir);
  off.interval_s = 0;
  RunControl none(off);
  CHECK_FALSE(none.enabled());
  Simulation other = small_bed(1);
  run_steps(other, 5, {}, none, nullptr);
  CHECK_FALSE(std::filesystem::exists(checkpoint_folder(dir)));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Progress after a resume: the percentage and time left are of the whole run, the rate of this session",
          "[dem][checkpoint][progress]") {
  // 600 of 1000 steps done before the resume, 100 in this session's 2 s with 120 particles:
  // 70 % done, 100 x 120 / 2 = 6000 particle-steps/s, 300 steps left at 50 steps/s = 6 s.
  const ProgressFigures resumed = progress_figures(600, 100, 1000, 120, 2.0);
  CHECK(resumed.fraction == Approx(0.7).epsilon(1e-12));
  CHECK(resumed.particle_steps_per_s == Approx(6000).epsilon(1e-12));
  CHECK(resumed.seconds_left == Approx(6).epsilon(1e-12));
  // A fresh run: 100 of 1000 steps, 900 left at 50 steps/s = 18 s.
  const ProgressFigures fresh = progress_figures(0, 100, 1000, 120, 2.0);
  CHECK(fresh.fraction == Approx(0.1).epsilon(1e-12));
  CHECK(fresh.seconds_left == Approx(18).epsilon(1e-12));
  // Nothing measured yet (no step, no time): no rate and no time left rather than a division by zero.
  const ProgressFigures none = progress_figures(600, 0, 1000, 120, 0.0);
  CHECK(none.fraction == Approx(0.6).epsilon(1e-12));
  CHECK(none.particle_steps_per_s == 0);
  CHECK(none.seconds_left == 0);
}

namespace {
// The first line a progress observer (label, total steps, quiet time 0, set up by `configure`)
// writes over 64 steps of the small bed: the line comes after every 64th step.
std::string first_progress_line(const std::string& label, std::int64_t total_steps,
                                const std::function<void(ProgressObserver&)>& configure) {
  std::FILE* sink = std::tmpfile();
  REQUIRE(sink);
  Simulation sim = small_bed(1);
  {
    ProgressObserver progress(label, total_steps, 0.0, sink);
    configure(progress);
    sim.run(64, {&progress});
  }
  std::rewind(sink);
  char text[256] = {};
  const bool got_line = std::fgets(text, sizeof text, sink) != nullptr;
  std::fclose(sink);
  REQUIRE(got_line);
  return std::string(text);
}
}  // namespace

TEST_CASE("Progress after a resume: the observer's line counts the steps of the sessions before",
          "[dem][checkpoint][progress]") {
  // After 64 steps of a 1000-step run, a fresh observer says 6 % (64 / 1000), one resumed at step
  // 600 says 66 %.
  CHECK_THAT(first_progress_line("bed", 1000, [](ProgressObserver&) {}), Catch::StartsWith("bed: 6% t="));
  CHECK_THAT(first_progress_line("bed", 1000, [](ProgressObserver& p) { p.count_from(600); }),
             Catch::StartsWith("bed: 66% t="));
}

TEST_CASE("Progress of a run without a step count: time elapsed instead of a percentage, and the case's detail",
          "[dem][progress]") {
  CHECK(open_progress_text(0.084, 3.1e6, 12) == "t=0.0840 s  3.10e+06 particle-steps/s  12 s elapsed");
  int asked = 0;
  // The slump case's: total steps 0, until its stop rule.
  const std::string line = first_progress_line("slump B1", 0, [&](ProgressObserver& p) {
    p.set_detail([&] {
      ++asked;
      return std::string("flow cone +3 mm");
    });
  });
  CHECK_THAT(line, Catch::StartsWith("slump B1: t="));
  CHECK_THAT(line, Catch::Contains(" s elapsed  flow cone +3 mm"));
  CHECK(line.find('%') == std::string::npos);
  CHECK(asked == 1);  // asked only for the line printed (after the 64th step)
}

namespace {
std::string bytes_of(const std::string& path) { return output_compare::read_file(path); }
void put_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}
}  // namespace

TEST_CASE("Checkpoint integrity: one flipped byte anywhere in any file is refused, never resumed", "[dem][checkpoint][security]") {
  const std::string dir = fresh_folder("flip");
  Simulation sim = small_bed(1);
  sim.run(30);
  {
    RunControl control(options_for(dir));
    control.write_checkpoint(sim, [](StateWriter& w) { w.pod(4.25); w.str("B1"); }, "interval");
  }
  const std::string folder = checkpoint_folder(dir);
  CheckpointOptions opt = options_for(dir);
  opt.resume = true;
  { RunControl ok(opt); CHECK(same_particles(ok.load_simulation(), sim)); }  // the intact checkpoint resumes
  for (const char* name : {"simulation-000000000030.bin", "case-000000000030.bin", "checkpoint.json", "../run.json"}) {
    const std::string path = join_path(folder, name);
    const std::string good = bytes_of(path);
    REQUIRE(!good.empty());
    // Every byte of the small files; about 400 offsets spread over the state file.
    const std::size_t stride = good.size() > 4000 ? good.size() / 400 : 1;
    int refused = 0, tried = 0;
    for (std::size_t at = 0; at < good.size(); at += stride) {
      std::string bad = good;
      bad[at] = static_cast<char>(bad[at] ^ 0x10);
      put_bytes(path, bad);
      ++tried;
      try {
        RunControl control(opt);
        (void)control.load_simulation();
        StateReader state = control.case_state();
        (void)state;
      } catch (const InputError&) {
        ++refused;
      }
    }
    put_bytes(path, good);
    INFO(name);
    CHECK(refused == tried);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint integrity: another run's checkpoint copied into a folder is refused with what differs",
          "[dem][checkpoint][security]") {
  const std::string a = fresh_folder("ident-a"), b = fresh_folder("ident-b");
  Simulation sim = small_bed(1);
  sim.run(10);
  const auto options = [](const std::string& dir, const std::string& mix) {
    CheckpointOptions o = options_for(dir);
    o.command = {"dem", "pump", "--mix", mix, "--speed-m-s", "0.53", "--out", dir};
    return o;
  };
  { RunControl ca(options(a, "A1")); ca.write_checkpoint(sim, nullptr, "interval"); }
  { RunControl cb(options(b, "B1")); cb.write_checkpoint(sim, nullptr, "interval"); }
  // A1's checkpoint folder copied over B1's.
  std::filesystem::remove_all(checkpoint_folder(b));
  std::filesystem::copy(checkpoint_folder(a), checkpoint_folder(b));
  CheckpointOptions resume_b = options(b, "A1");  // what `dem resume` runs: the checkpoint's own command
  resume_b.resume = true;
  CHECK_THROWS_WITH(RunControl(resume_b), Catch::Contains("not of this folder's run") && Catch::Contains("mix 'A1' against 'B1'"));
  // B1's own checkpoint, resumed by a command of another mix.
  CheckpointOptions resume_a = options(a, "B1");
  resume_a.resume = true;
  CHECK_THROWS_WITH(RunControl(resume_a), Catch::Contains("not of the run being resumed") && Catch::Contains("mix 'A1' against 'B1'"));
  // A state file of another particle count under the manifest's name is refused by its checksum.
  Simulation other = small_bed(1);
  other.remove_particles([](std::size_t i) { return i != 5; });
  const std::string sim_file = join_path(checkpoint_folder(a), "simulation-000000000010.bin");
  other.save(sim_file);
  CheckpointOptions again = options(a, "A1");
  again.resume = true;
  CHECK_THROWS_WITH(RunControl(again), Catch::Contains("checksum"));
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST_CASE("Checkpoint integrity: a fresh run into a folder holding a checkpoint is refused unless told to replace it",
          "[dem][checkpoint][security]") {
  const std::string dir = fresh_folder("replace");
  Simulation sim = small_bed(1);
  { RunControl control(options_for(dir)); control.write_checkpoint(sim, nullptr, "SIGTERM"); }
  CHECK_THROWS_AS(RunControl(options_for(dir)), InfeasibleError);
  CHECK_THROWS_WITH(RunControl(options_for(dir)), Catch::Contains("--replace") && Catch::Contains("dem resume"));
  CHECK(std::filesystem::exists(join_path(checkpoint_folder(dir), "checkpoint.json")));
  CheckpointOptions replace = options_for(dir);
  replace.replace = true;
  { RunControl control(replace); }
  CHECK_FALSE(std::filesystem::exists(checkpoint_folder(dir)));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint integrity: a state file with 4 bytes changed in its neighbour list is refused, not followed",
          "[dem][checkpoint][security]") {
  Simulation sim = small_bed(1);
  sim.run(4000);  // fallen onto each other: a list with pairs (the lattice starts 1.2 mm apart)
  const std::string path = scratch_name("neighbours.bin");
  sim.save(path);
  const std::string good = bytes_of(path);
  // The half list is saved as three arrays of the same length nn, each after its uint64 length:
  // neighbours (int32), shear and rolling histories (3 doubles each). Found by that pattern.
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    if (at + 8 <= good.size()) std::memcpy(&v, good.data() + at, 8);
    return v;
  };
  std::size_t list = 0;
  std::uint64_t nn = 0;
  for (std::size_t at = 0; at + 8 < good.size() && !list; ++at) {
    const std::uint64_t n = u64(at);
    if (n < 4 || n > good.size() / 28) continue;
    if (u64(at + 8 + 4 * n) == n && u64(at + 16 + 28 * n) == n) {
      list = at + 8;
      nn = n;
    }
  }
  REQUIRE(list > 0);
  int refused = 0;
  for (std::uint64_t k = 0; k < nn; k += std::max<std::uint64_t>(1, nn / 50)) {
    for (const std::int32_t value : {std::int32_t{-7}, std::int32_t{1 << 30}, std::int32_t{100000}}) {
      std::string bad = good;
      std::memcpy(bad.data() + list + 4 * k, &value, 4);
      put_bytes(path, bad);
      try {
        (void)Simulation::load(path);
      } catch (const InputError& e) {
        ++refused;
        CHECK_THAT(std::string(e.what()), Catch::Contains("neighbour"));
      }
    }
  }
  CHECK(refused > 0);
  CHECK(refused == 3 * static_cast<int>((nn + std::max<std::uint64_t>(1, nn / 50) - 1) / std::max<std::uint64_t>(1, nn / 50)));
  std::filesystem::remove(path);
}

TEST_CASE("Checkpoint integrity: a state file whose flag byte is neither 0 nor 1 is refused (fuzz_checkpoint)",
          "[dem][checkpoint][security]") {
  // What fuzz_checkpoint found: a bool loaded from a byte 3 (undefined behaviour under UBSan).
  const std::string hex =
      "130000000000000050554d5053494d2d44454d2d53544154452d32000000000000000000000000000000001f85eb51b89e23"
      "c000000000000000009a9999999999c93f9a9999999999c93f01000000000000009a9999999999c93f0000000000408f4000"
      "0000000000f03f64000000b77f00000000000001000000010000000000000000000000010000000000000005000000000000"
      "00676c617373000000000088a3400000000084d78741000000000000d03f0100000000000000050000000000000073746565"
      "6c000000000046be40000000e876484742333333333333d33f0100000000000000333333333333d33f0ad7a3703d0ac73f7b"
      "14ae47e17ab43f000000000000000000000000006ae8400100000000000000333333333333d33f0ad7a3703d0ac73f7b14ae"
      "47e17ab43f000000000000000000000000006ae840030000000000000000000000000000000000000000000000ed626cf0ff"
      "62693f07f0164850fc783f0000000000000000ed626cf0ff62693f07f0164850fc883f0000000000000000ed626cf0ff6269"
      "3f030000000000000000000000000000000000000000000000a802a131287672bf00000000000000000000000000000000a8"
      "02a131287672bf00000000000000000000000000000000a802a131287672bf03000000000000000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
      "0000000000000000000000030000000000000000000000000000000000000000000000a587a85fe5b866bf00000000000000"
      "000000000000000000a587a85fe5b866bf00000000000000000000000000000000a587a85fe5b866bf030000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
      "0000000000000000000000000000000000000000000300000000000000fa7e6abc7493683ffa7e6abc7493683ffa7e6abc74"
      "93683f0300000000000000e951b664a587323fe951b664a587323fe951b664a587323f0300000000000000f8570d84aa7c11"
      "3ef8570d84aa7c113ef8570d84aa7c113e030000000000000000000003000000000000000000000000000000010000000000"
      "000002000000000000000300000000000000ffffffffffffffffffffffff0300000000000000000000000000000000000000"
      "01000000000000000500000000000000666c6f6f720000000000000000000000000000000000000000000000000000000000"
      "00000000000000000000000000000000000000000000000000f03f000000000000f03f000000000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000010000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000003000000000000000000000000000000000000000000"
      "00001361c3d32b65693f07f0164850fc783f00000000000000001361c3d32b65693f07f0164850fc883f0000000000000000"
      "1361c3d32b65693f030000000000000000000000000000000000000000000000000000000000000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000003000000000000000000000000000000000000"
      "00000000001361c3d32b65693f07f0164850fc783f00000000000000001361c3d32b65693f07f0164850fc883f0000000000"
      "0000001361c3d32b65693f030000000000000000000000000000000000000000000000000000000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000030000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
      "000000000000000000000000000000000000000000589cf82dd113463f0000000000000000010000000000000000fa7e6abc"
      "7493683f623255302aa9433f0000000000000000";
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) bytes += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
  const std::string path = scratch_name("flag.bin");
  put_bytes(path, bytes);
  CHECK_THROWS_AS(Simulation::load(path), InputError);
  std::filesystem::remove(path);
}
