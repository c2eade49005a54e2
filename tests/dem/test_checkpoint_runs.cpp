// `pumpsim dem pump` and `pumpsim dem slump` stopped at a chosen step (--stop-at-step, which acts
// as SIGINT does) and continued by `pumpsim dem resume DIR`: the particle state at a later step is
// the uninterrupted run's bit for bit (the checkpoints' simulation and case files compared), and
// the finished outputs (time series, summary, VTK, plot data) are the same files. Small cases.
#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include "models/dem/engine/simulation.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "src/core/errors.hpp"
#include "src/io/process.hpp"
#include "tests/dem/test_checkpoint_compare.hpp"

using namespace output_compare;

namespace {

const std::string kRunsPump =
    "dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 0.05 --piston-start-m 3.0 --end-time-s 0.03 --threads 1";
// A 0.3-scale cone (30/60/90 mm: a few hundred particles) with a soft material (step 8e-5 s) and a
// short flow.
const std::string kRunsSlump =
    "dem slump --mix B1 --fills 1 --cone-scale 0.3 --shear-modulus-scale 0.001 --max-flow-time-s 0.2 --lift-speed-m-s 0.12 "
    "--snapshot-interval-s 0.1 --quiet --threads 1";

template <class T> bool runs_same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0);
}

// The particle and wall states of two checkpoints, bit for bit (the files themselves may differ in
// the padding bytes of the saved configuration struct, which hold no state).
bool same_checkpoint_state(const std::string& a, const std::string& b) {
  using namespace pumpsim::dem;
  const auto load = [](const std::string& dir) {
    return Simulation::load(checkpoint_folder(dir) + "/" + read_checkpoint_manifest(checkpoint_folder(dir)).simulation_file);
  };
  const Simulation sa = load(a), sb = load(b);
  const auto& pa = sa.particles();
  const auto& pb = sb.particles();
  bool walls = sa.walls().size() == sb.walls().size();
  for (std::size_t w = 0; walls && w < sa.walls().size(); ++w)
    walls = std::memcmp(&sa.walls()[w].origin, &sb.walls()[w].origin, sizeof(Vec3)) == 0 &&
            std::memcmp(&sa.walls()[w].force, &sb.walls()[w].force, sizeof(Vec3)) == 0;
  return walls && sa.step_count() == sb.step_count() && sa.time_s() == sb.time_s() &&
         sa.neighbour_builds() == sb.neighbour_builds() && runs_same_bytes(pa.position, pb.position) &&
         runs_same_bytes(pa.velocity, pb.velocity) && runs_same_bytes(pa.angular_velocity, pb.angular_velocity) &&
         runs_same_bytes(pa.force, pb.force) && runs_same_bytes(pa.torque, pb.torque) && runs_same_bytes(pa.id, pb.id) &&
         runs_same_bytes(pa.contact_count, pb.contact_count);
}

std::int64_t steps_of(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/summary.json")).at("steps").get<std::int64_t>();
}

// The uninterrupted run.
std::string run_straight(const std::string& command, const std::string& name) {
  const std::string straight = fresh(name + "-straight");
  REQUIRE(run_pumpsim(command + " --out " + straight).exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(straight + "/checkpoint"));  // a finished run leaves none
  return straight;
}

// straight: uninterrupted; a: stopped at `late`; b: stopped at `early`, resumed and stopped again at
// `late` (the same state as a's), then resumed to the end: the straight run's outputs. b's last
// session starts at `late` as a's would, so a is not run to the end (it would repeat b's last part).
void check_resume(const std::string& command, const std::string& name, const std::string& straight,
                  std::int64_t early, std::int64_t late) {
  const std::string a = fresh(name + "-a"), b = fresh(name + "-b");

  const auto ra = run_pumpsim(command + " --out " + a + " --stop-at-step " + std::to_string(late));
  REQUIRE(ra.exit_code == pumpsim::kExitInterrupted);
  CHECK_THAT(ra.output, Catch::Contains("resume with: pumpsim dem resume " + a));
  const auto rb = run_pumpsim(command + " --out " + b + " --stop-at-step " + std::to_string(early));
  REQUIRE(rb.exit_code == pumpsim::kExitInterrupted);
  CHECK_FALSE(std::filesystem::exists(b + "/summary.json"));  // nothing that looks finished
  const auto rb2 = run_pumpsim("dem resume " + b + " --stop-at-step " + std::to_string(late));
  REQUIRE(rb2.exit_code == pumpsim::kExitInterrupted);
  CHECK_THAT(rb2.output, Catch::Contains("resuming from step " + std::to_string(early)));
  // The state at `late`: particles, walls, time, step, neighbour builds (the observers' sums show
  // in the outputs below).
  CHECK(same_checkpoint_state(a, b));

  REQUIRE(run_pumpsim("dem resume " + b).exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(b + "/checkpoint"));
  CHECK(difference(straight, b) == "");
  CHECK(steps_of(b) == steps_of(straight));
  for (const auto& d : {straight, a, b}) std::filesystem::remove_all(d);
}

}  // namespace

TEST_CASE("Checkpoint runs: dem pump stopped and resumed gives the uninterrupted run's state and outputs",
          "[dem][checkpoint]") {
  check_resume(kRunsPump, "pump", run_straight(kRunsPump, "pump"), 250, 500);  // of 680 steps (dt 4.41e-5 s)
}

TEST_CASE("Checkpoint runs: dem slump stopped while settling and in the flow gives the uninterrupted outputs",
          "[dem][checkpoint]") {
  // Stopped while the fill settles (step 300 of at least 1250: the settling lasts 0.1 s or more),
  // then again after the lift started (the late step is taken from the uninterrupted run).
  const std::string straight = run_straight(kRunsSlump, "slump");
  const auto summary = nlohmann::json::parse(read_file(straight + "/summary.json"));
  const double dt = summary.at("time_step_s").get<double>();
  const std::int64_t lift = std::llround(summary.at("times_s").at("lift_start").get<double>() / dt);
  const std::int64_t steps = summary.at("steps").get<std::int64_t>();
  REQUIRE(steps > lift + 20);
  check_resume(kRunsSlump, "slump", straight, 300, lift + (steps - lift) / 2);
}

TEST_CASE("Checkpoint runs: SIGTERM stops dem pump with a checkpoint, exit code 5 and how to resume",
          "[dem][checkpoint]") {
  const std::string dir = fresh("sigterm");
  // A longer run, so that the signal arrives while it steps.
  std::vector<std::string> argv = words("dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 0.05 --piston-start-m 3.0 "
                                        "--end-time-s 5 --threads 1 --out " + dir);
  argv.insert(argv.begin(), PUMPSIM_BINARY);
  const pid_t pid = pumpsim::spawn_process(argv, dir + ".log");
  REQUIRE(pid > 0);
  // Wait until it steps (its vtk/ folder appears once the set-up is done), then stop it.
  for (int i = 0; i < 200 && !std::filesystem::exists(dir + "/vtk"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  REQUIRE(kill(pid, SIGTERM) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == pumpsim::kExitInterrupted);
  const std::string log = read_file(dir + ".log");
  CHECK_THAT(log, Catch::Contains("stopped by SIGTERM at step"));
  CHECK_THAT(log, Catch::Contains("resume with: pumpsim dem resume " + dir));
  const auto m = pumpsim::dem::read_checkpoint_manifest(pumpsim::dem::checkpoint_folder(dir));
  CHECK(m.reason == "SIGTERM");
  CHECK(m.step > 0);
  CHECK_FALSE(std::filesystem::exists(dir + "/summary.json"));
  // Resumed for a few steps only (then stopped again at a step of our choosing).
  const auto again = run_pumpsim("dem resume " + dir + " --stop-at-step " + std::to_string(m.step + 20));
  CHECK(again.exit_code == pumpsim::kExitInterrupted);
  CHECK(pumpsim::dem::read_checkpoint_manifest(pumpsim::dem::checkpoint_folder(dir)).step == m.step + 20);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir + ".log");
}

TEST_CASE("Checkpoint runs: dem resume without a checkpoint is refused naming the file", "[dem][checkpoint]") {
  const std::string dir = fresh("none");
  std::filesystem::create_directories(dir);
  const auto r = run_pumpsim("dem resume " + dir);
  CHECK(r.exit_code == pumpsim::kExitInput);
  CHECK_THAT(r.output, Catch::Contains("checkpoint/checkpoint.json") && Catch::Contains("nothing to resume"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Checkpoint runs: SIGTERM during a long set-up (1 mm MPs) ends dem pump within a second",
          "[dem][checkpoint][security]") {
  const std::string dir = fresh("setup-signal");
  std::vector<std::string> argv = words("dem pump --mix B1 --speed-m-s 0.53 --mp-diameter-mm 1 --threads 1 --out " + dir);
  argv.insert(argv.begin(), PUMPSIM_BINARY);
  const std::string log = dir + ".log";
  const pid_t pid = pumpsim::spawn_process(argv, log);
  REQUIRE(pid > 0);
  // The line saying what the set-up does comes first; then the packing runs for minutes.
  for (int i = 0; i < 200 && read_file(log).find("setting up the case") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK_THAT(read_file(log), Catch::Contains("setting up the case: packing"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  REQUIRE(kill(pid, SIGTERM) == 0);
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  pid_t done = 0;
  while ((done = ::waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (done == 0) {  // not honoured: stop it for good, and fail
    kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  CHECK(done == pid);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(1));
  CHECK(WIFSIGNALED(status));
  CHECK_THAT(read_file(log), Catch::Contains("stopped by a signal during the set-up"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove(log);
}

TEST_CASE("Checkpoint runs: a fresh dem pump into a folder with a checkpoint is refused unless --replace",
          "[dem][checkpoint][security]") {
  const std::string dir = fresh("replace-cli");
  const std::string pump = "dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 0.05 --piston-start-m 3.0 "
                           "--end-time-s 0.002 --threads 1 --out " + dir;
  REQUIRE(run_pumpsim(pump + " --stop-at-step 3").exit_code == pumpsim::kExitInterrupted);
  const auto refused = run_pumpsim(pump);
  CHECK(refused.exit_code == pumpsim::kExitInfeasible);
  CHECK_THAT(refused.output, Catch::Contains("holds the checkpoint of a stopped run") && Catch::Contains("--replace"));
  CHECK(std::filesystem::exists(dir + "/checkpoint/checkpoint.json"));
  const auto replaced = run_pumpsim(pump + " --replace");
  INFO(replaced.output);
  CHECK(replaced.exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(dir + "/checkpoint"));
  CHECK(std::filesystem::exists(dir + "/summary.json"));
  std::filesystem::remove_all(dir);
}
