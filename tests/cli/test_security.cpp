// Security and integrity, end to end (docs/security.md): data never reaches a shell, model files
// and inputs are verified before use, output folders are written whole, impossible results are
// refused. Each case is a reproducer of issue 21.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "src/io/csv.hpp"
#include "src/io/plot.hpp"
#include "src/io/tables.hpp"
#include "tests/run_program.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path scratch_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("pumpsim-sec-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string sec_read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void sec_write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// A CSV field as RFC 4180 writes it (quoted when it holds a comma, a quote or a line break).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The bundled measurement table without its comment lines, with `edit` applied to each data line's fields.
std::string measurement_table(const std::function<void(std::vector<std::string>&)>& edit) {
  std::ifstream in("data/pumping_test.csv");
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      out += line + "\n";
      header = false;
      continue;
    }
    // The bundled rows quote only their last field (source): split the rest at commas.
    const auto quote = line.find('"');
    std::string head = quote == std::string::npos ? line : line.substr(0, quote);
    const std::string tail = quote == std::string::npos ? "" : line.substr(quote);
    std::vector<std::string> fields;
    std::size_t at = 0;
    for (std::size_t c; (c = head.find(',', at)) != std::string::npos; at = c + 1) fields.push_back(head.substr(at, c - at));
    edit(fields);
    for (const auto& f : fields) out += csv_field(f) + ",";
    out += tail + "\n";
  }
  return out;
}

// Every plot a report links exists, or the report says it is missing.
void check_plots(const fs::path& out, const std::string& report, const std::string& ext) {
  if (!pumpsim::gnuplot_available()) {
    CHECK_THAT(report, Contains("Missing plots"));
    return;
  }
  CHECK_THAT(report, !Contains("Missing plots"));
  int images = 0;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ext) {
      ++images;
      CHECK(fs::file_size(e.path()) > 1000);
    }
  CHECK(images >= 2);
}

// The strings of issue 21: each would run `touch <marker>` if it reached a shell or gnuplot's
// backquote expansion; plus $, a backquote, quotes, a newline and ';' alone.
std::vector<std::string> hostile_strings(const fs::path& marker) {
  const std::string m = marker.string();
  return {"A1`touch " + m + "`", "s$(touch " + m + ")", "x';touch " + m + ";'", "x\";touch " + m + ";\"",
          "price$5", "a`b", "q'uo\"te", "new\nline", "semi;colon"};
}

}  // namespace

TEST_CASE("Security: a mix id that would run a command reaches no shell, and every plot is drawn", "[cli][security]") {
  const fs::path dir = scratch_dir("mix-id");
  const fs::path marker = dir / "PWNED";
  // The nine mixes of the bundled table, each renamed to one of the nine hostile strings.
  const std::vector<std::string> ids = hostile_strings(marker);
  const std::vector<std::string> mixes = {"A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"};
  REQUIRE(ids.size() == mixes.size());
  const fs::path data = dir / "data.csv", out = dir / "report";
  sec_write_text(data, measurement_table([&](std::vector<std::string>& f) {
               for (std::size_t k = 0; k < mixes.size(); ++k)
                 if (f[1] == mixes[k]) f[1] = ids[k];  // the mix_id column
             }));
  const ProgramRun r = run_pumpsim_args({"validate", "--data", data.string(), "--models", "kaplan", "--out", out.string()});
  INFO(r.out);
  CHECK(r.exit_code == 0);
  CHECK_FALSE(fs::exists(marker));
  const std::string report = sec_read_text(out / "report.md");
  check_plots(out, report, ".svg");
  if (pumpsim::gnuplot_available()) {
    int loss_plots = 0;
    for (const auto& e : fs::directory_iterator(out))
      loss_plots += e.path().extension() == ".svg" && e.path().filename().string().rfind("loss_vs_flow_", 0) == 0;
    CHECK(loss_plots == 9);  // one per mix, each under its own sanitised name
  }
  fs::remove_all(dir);
}

TEST_CASE("Security: an --out that would run a command is a folder name, nothing more", "[cli][security]") {
  const fs::path dir = scratch_dir("out-name");
  const fs::path marker = dir / "PWNED";
  for (const std::string& name : hostile_strings(marker)) {
    if (name.find('/') != std::string::npos) continue;  // a '/' in the name would be a subfolder
    INFO("--out name: " << name);
    const fs::path out = dir / ("o" + name);
    const ProgramRun r = run_pumpsim_args({"validate", "--models", "kaplan", "--references", "none", "--out", out.string()});
    INFO(r.out);
    CHECK(r.exit_code == 0);
    CHECK(fs::is_directory(out));
    CHECK_FALSE(fs::exists(marker));
    check_plots(out, sec_read_text(out / "report.md"), ".svg");
  }
  // The issue's own: a folder in a path whose parent's name holds $(...).
  const fs::path nested = dir / ("o$(touch " + marker.string() + ")");
  const ProgramRun r = run_pumpsim_args({"validate", "--models", "kaplan", "--out", (nested / "r").string()});
  CHECK(r.exit_code == 0);
  CHECK_FALSE(fs::exists(marker));
  fs::remove_all(dir);
}

TEST_CASE("Security: a column name that would run a command reaches no shell in diagnose", "[cli][security]") {
  const fs::path dir = scratch_dir("column");
  const fs::path marker = dir / "PWNED";
  const fs::path base = dir / "synth.csv";
  // A covariate zz with a strong effect, so that diagnose ranks it and plots the residual against it.
  REQUIRE(run_pumpsim_args({"synth", "--effect", "covariate_linear", "--covariate", "zz", "--param", "a=0", "--param",
                            "b=400", "--random-covariate", "zz=0:10", "--seed", "3", "--out", base.string()})
              .exit_code == 0);
  const std::string table = sec_read_text(base);
  // The column, a backquoted command, the other characters together, and a covariate
  // named like a path (`w/c` made diagnose fail on a file name).
  const std::vector<std::string> names = {"s$(touch " + marker.string() + ")", "A1`touch " + marker.string() + "`",
                                          "x';touch " + marker.string() + ";\"$5\nnl", "w/c"};
  int k = 0;
  for (const std::string& name : names) {
    INFO("column name: " << name);
    // The header is the first line that is not a comment.
    std::string renamed = table;
    std::size_t start = 0;
    while (renamed[start] == '#') start = renamed.find('\n', start) + 1;
    const std::size_t header_end = renamed.find('\n', start);
    std::string header = renamed.substr(start, header_end - start);
    const auto at = header.find(",zz");
    REQUIRE(at != std::string::npos);
    header.replace(at + 1, 2, csv_field(name));
    renamed.replace(start, header_end - start, header);
    const fs::path data = dir / ("data" + std::to_string(k) + ".csv");
    const fs::path out = dir / ("diag" + std::to_string(k++));
    sec_write_text(data, renamed);
    const ProgramRun r = run_pumpsim_args({"diagnose", "--data", data.string(), "--dem-summary", "none", "--permutations",
                                           "49", "--no-pairs", "--effects", "covariate_linear,yield_wall_stress",
                                           "--quiet", "--out", out.string()});
    INFO(r.out);
    CHECK(r.exit_code == 0);
    CHECK_FALSE(fs::exists(marker));
    const std::string md = sec_read_text(out / "diagnosis.md");
    check_plots(out, md, ".png");
    // The residual against the column is among the plots, under a sanitised file name.
    const std::string title = pumpsim::gnuplot_quote("Residual of kaplan against " + name);
    bool plotted = false;
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string f = e.path().filename().string();
      CHECK(f.find_first_of("$`'\";\n/ ") == std::string::npos);
      plotted = plotted || (f.rfind("residual_vs_", 0) == 0 && e.path().extension() == ".gp" &&
                            sec_read_text(e.path()).find("set title " + title) != std::string::npos);
    }
    CHECK(plotted);
  }
  fs::remove_all(dir);
}

TEST_CASE("Security: gnuplot strings are single-quoted, nothing inside is expanded", "[cli][security]") {
  CHECK(pumpsim::gnuplot_quote("a`id`$(x)@m") == "'a`id`$(x)@m'");
  CHECK(pumpsim::gnuplot_quote("it's") == "'it''s'");
  CHECK(pumpsim::gnuplot_quote("two\nlines") == "'two lines'");
}

TEST_CASE("Security: a plot of a million rows is thinned", "[cli][security]") {
  const fs::path dir = scratch_dir("thin");
  pumpsim::PlotSpec spec;
  pumpsim::PlotSeries s;
  for (int i = 0; i < 1000000; ++i) {
    s.x.push_back(i);
    s.y.push_back(i % 97);
  }
  spec.series.push_back(s);
  pumpsim::render_plot(spec, (dir / "big").string());
  const std::string gp = sec_read_text(dir / "big.gp");
  CHECK(std::count(gp.begin(), gp.end(), '\n') <= static_cast<long>(pumpsim::kMaxPlotPoints) + 50);
  if (pumpsim::gnuplot_available()) CHECK(fs::file_size(dir / "big.svg") < 10'000'000);
  fs::remove_all(dir);
}

TEST_CASE("Security: a corrected model naming itself or another in a cycle is refused, exit 3", "[cli][security]") {
  const fs::path dir = scratch_dir("cycle");
  const auto model = [](const std::string& base, const std::string& c) {
    return "{\"pumpsim_corrected_model\": 1, \"base_model\": \"" + base +
           "\", \"effects\": [{\"kind\": \"yield_wall_stress\", \"parameters\": {\"c\": " + c + "}}]}";
  };
  const std::string self = (dir / "self.json").string(), a = (dir / "a.json").string(), b = (dir / "b.json").string();
  sec_write_text(self, model(self, "1"));
  sec_write_text(a, model(b, "1"));
  sec_write_text(b, model(a, "1"));
  for (const auto& file : {self, a}) {
    const ProgramRun p = run_pumpsim_args({"predict", "--mix", "B1", "--flow-m3h", "15", "--diameter-mm", "100",
                                           "--length-m", "50", "--model", file});
    INFO(p.out);
    CHECK(p.exit_code == 3);
    CHECK_THAT(p.out, Contains("cycle"));
    const ProgramRun v = run_pumpsim_args({"validate", "--models", file, "--out", (dir / "v").string()});
    CHECK(v.exit_code == 3);
    CHECK_FALSE(fs::exists(dir / "v"));
  }
  fs::remove_all(dir);
}

TEST_CASE("Security: a corrected model giving an infinite or negative pressure is refused", "[cli][security]") {
  // covariate_linear[x] is an empirical term: its parameters declare no physical range, so the file
  // loads and its result is what is checked (a = 1e308 Pa/m over 50 m is not finite; -1e9 Pa/m is a
  // friction pushing the concrete).
  const fs::path dir = scratch_dir("impossible");
  for (const auto& [a, what] : {std::pair<std::string, std::string>{"1e308", "not a finite number"}, {"-1e9", "negative"}}) {
    const std::string file = (dir / "m.json").string();
    sec_write_text(file, "{\"pumpsim_corrected_model\": 1, \"base_model\": \"kaplan\", \"effects\": [{\"kind\": "
                     "\"covariate_linear\", \"covariate\": \"x\", \"covariate_reference\": 0, \"parameters\": "
                     "{\"a\": " + a + ", \"b\": 0}}]}");
    const ProgramRun p = run_pumpsim_args({"predict", "--mix", "B1", "--flow-m3h", "15", "--diameter-mm", "100",
                                           "--length-m", "50", "--column", "x=0", "--model", file, "--json"});
    INFO(p.out);
    CHECK(p.exit_code == 3);
    CHECK_THAT(p.out, Contains("impossible result") && Contains(what));
    CHECK_THAT(p.out, !Contains("inf MPa") && !Contains("null"));
  }
  fs::remove_all(dir);
}

TEST_CASE("Security: a corrected model whose parameter lies outside its declared physical range is refused, exit 3",
          "[cli][security]") {
  const fs::path dir = scratch_dir("range");
  const std::string file = (dir / "m.json").string();
  const auto model = [](const std::string& effects) {
    return "{\"pumpsim_corrected_model\": 1, \"base_model\": \"kaplan\", \"effects\": [" + effects + "]}";
  };
  const auto predict = [&] {
    return run_pumpsim_args({"predict", "--mix", "B1", "--flow-m3h", "15", "--diameter-mm", "100", "--length-m", "50",
                             "--model", file});
  };
  const std::string wall = "{\"kind\": \"yield_wall_stress\", \"parameters\": {\"c\": ";
  // Inside its range [0, 200] the file is a model.
  sec_write_text(file, model(wall + "28}}"));
  CHECK(predict().exit_code == 0);
  // Below and above it (c = -1000 is a friction pushing the concrete, 1e308 a runaway), and in the second
  // effect of two (k of filling_coefficient, [0.5, 1]): refused, naming the effect, the parameter and the range.
  const struct {
    std::string effects, named;
  } cases[] = {{wall + "-1000}}", "parameter 'c' = -1000 lies outside its declared physical range [0, 200]"},
               {wall + "1e308}}", "parameter 'c' = 1e+308 lies outside its declared physical range [0, 200]"},
               {wall + "28}}, {\"kind\": \"filling_coefficient\", \"parameters\": {\"k\": 1.5}}",
                "effect 2 (filling_coefficient): parameter 'k' = 1.5 lies outside its declared physical range [0.5, 1]"}};
  for (const auto& c : cases) {
    sec_write_text(file, model(c.effects));
    const ProgramRun p = predict();
    INFO(p.out);
    CHECK(p.exit_code == 3);
    CHECK_THAT(p.out, Contains(file) && Contains(c.named));
    CHECK_THAT(p.out, !Contains("total:"));
    // validate refuses it before writing anything.
    const ProgramRun v = run_pumpsim_args({"validate", "--models", file, "--out", (dir / "v").string()});
    CHECK(v.exit_code == 3);
    CHECK_THAT(v.out, Contains(c.named));
    CHECK_FALSE(fs::exists(dir / "v"));
  }
  fs::remove_all(dir);
}

TEST_CASE("Security: a corrected model with a number JSON cannot hold (1e999) is refused, exit 3", "[cli][security]") {
  const fs::path dir = scratch_dir("overflow");
  const std::string file = (dir / "m.json").string();
  sec_write_text(file, "{\"pumpsim_corrected_model\": 1, \"base_model\": \"kaplan\", \"effects\": [{\"kind\": "
                   "\"yield_wall_stress\", \"parameters\": {\"c\": 2e947075}}]}");
  const ProgramRun p = run_pumpsim_args({"predict", "--mix", "B1", "--flow-m3h", "15", "--diameter-mm", "100",
                                         "--length-m", "50", "--model", file});
  INFO(p.out);
  CHECK(p.exit_code == 3);
  CHECK_THAT(p.out, Contains(file) && Contains("not valid JSON"));
  fs::remove_all(dir);
}

TEST_CASE("Security: a corrected-model name that is a FIFO is refused at once, never read", "[cli][security]") {
  const fs::path dir = scratch_dir("fifo");
  const std::string file = (dir / "m.json").string();
  REQUIRE(::mkfifo(file.c_str(), 0600) == 0);
  const ProgramRun p = run_pumpsim_args({"predict", "--mix", "B1", "--flow-m3h", "15", "--diameter-mm", "100",
                                         "--length-m", "50", "--model", file});
  INFO(p.out);
  CHECK(p.exit_code == 3);
  CHECK_THAT(p.out, Contains(file) && Contains("regular file"));
  fs::remove_all(dir);
}

TEST_CASE("Security: a non-UTF-8 byte in a test_id is exit 3 at its line, nothing written", "[cli][security]") {
  const fs::path dir = scratch_dir("utf8");
  const fs::path data = dir / "bad.csv", out = dir / "out";
  sec_write_text(data, measurement_table([](std::vector<std::string>& f) {
               if (f[0] == "B1-15") f[0] = "B1-\xff-15";
             }));
  const ProgramRun r = run_pumpsim_args({"validate", "--data", data.string(), "--out", out.string()});
  INFO(r.out);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Contains("not UTF-8"));
  CHECK_THAT(r.out, Contains(data.string() + ":"));
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST_CASE("Security: inputs that are not regular files are refused at once", "[cli][security]") {
  const fs::path dir = scratch_dir("devices");
  const fs::path fifo = dir / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const std::string& input : {std::string("/dev/zero"), std::string("/dev/urandom"), fifo.string(), dir.string()}) {
    INFO(input);
    const auto t0 = std::chrono::steady_clock::now();
    const ProgramRun r = run_pumpsim_args({"validate", "--data", input, "--out", (dir / "out").string()});
    CHECK(r.exit_code == 3);
    CHECK_THAT(r.out, Contains("not a regular file"));
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
  }
  CHECK_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST_CASE("Security: tau0_LL above the bulk's tau0 is refused with its reason", "[cli][security]") {
  const fs::path dir = scratch_dir("tau0ll");
  const fs::path data = dir / "d.csv";
  sec_write_text(data, measurement_table([](std::vector<std::string>& f) {
               if (f[0] == "B1-15") f[7] = "1e12";  // tau0_ll_Pa
             }));
  const ProgramRun r = run_pumpsim_args({"validate", "--data", data.string(), "--out", (dir / "o").string()});
  INFO(r.out);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Contains("tau0_ll_Pa = 1e+12 exceeds the bulk's tau0_Pa"));
  fs::remove_all(dir);
}

TEST_CASE("Security: dem impact refuses inputs whose overlap would pass the spheres through each other",
          "[cli][security][dem]") {
  const ProgramRun r = run_pumpsim_args(words(
      "dem impact --radius-m 1 --youngs-modulus-pa 1000 --velocity-m-s 1000 --density-kg-m3 100000 --json"));
  INFO(r.out);
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Contains("overlap"));
  CHECK_THAT(r.out, !Contains("\"restitution\""));
}

TEST_CASE("Security: an output folder is replaced whole, and a second run into it is refused", "[cli][security]") {
  const fs::path dir = scratch_dir("whole");
  const fs::path out = dir / "report";
  REQUIRE(run_pumpsim_args({"validate", "--models", "kaplan", "--out", out.string()}).exit_code == 0);
  sec_write_text(out / "stale_plot.svg", "from an earlier run");
  const std::string before = sec_read_text(out / "report.md");
  // A failing run (bad input) leaves the earlier folder as it was.
  const fs::path bad = dir / "bad.csv";
  sec_write_text(bad, measurement_table([](std::vector<std::string>& f) { f[6] = "-1"; }));
  CHECK(run_pumpsim_args({"validate", "--data", bad.string(), "--out", out.string()}).exit_code == 3);
  CHECK(sec_read_text(out / "report.md") == before);
  CHECK(fs::exists(out / "stale_plot.svg"));
  // A good run replaces it: the earlier run's files do not survive beside the new ones.
  REQUIRE(run_pumpsim_args({"validate", "--models", "kaplan,jgj", "--out", out.string()}).exit_code == 0);
  CHECK_FALSE(fs::exists(out / "stale_plot.svg"));
  CHECK(fs::exists(out / "report.md"));
  // Nothing is left beside it (no staging folder, no lock, no temporaries).
  std::vector<std::string> beside;
  for (const auto& e : fs::directory_iterator(dir)) beside.push_back(e.path().filename().string());
  std::sort(beside.begin(), beside.end());
  CHECK(beside == std::vector<std::string>{"bad.csv", "report"});
  for (const auto& e : fs::recursive_directory_iterator(out))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  // Another run holding the folder's lock: refused, exit 4, the folder untouched.
  const fs::path lock = dir / ".report.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  const ProgramRun second = run_pumpsim_args({"validate", "--models", "kaplan", "--out", out.string()});
  CHECK(second.exit_code == 4);
  CHECK_THAT(second.out, Contains("another pumpsim run is writing into"));
  ::close(fd);
  fs::remove_all(dir);
}

TEST_CASE("Security: a table of 100,000 columns loads in linear time", "[cli][security]") {
  const fs::path dir = scratch_dir("columns");
  const fs::path data = dir / "wide.csv";
  std::string header = "test_id,mix_id,section,diameter_mm,flow_m3h,tau0_Pa,mu_Pas,tau0_ll_Pa,mu_ll_Pas,measured_MPa_per_m";
  std::string row1 = "T1,B1,horizontal,100,15,28,20.1,12.2,2.2,0.0419", row2 = "T2,B1,horizontal,100,20,28,20.1,12.2,2.2,0.05";
  for (int k = 0; k < 99990; ++k) {  // with the 10 named: 100,000 columns, the limit
    header += ",c" + std::to_string(k);
    row1 += ",1";
    row2 += ",2";
  }
  sec_write_text(data, header + "\n" + row1 + "\n" + row2 + "\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto rows = pumpsim::load_measurements(data.string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].covariates.size() == 99990);
  CHECK(rows[1].covariates.at("c99989") == 2.0);
  CHECK(seconds < 5.0);  // quadratic: 20 s and more
  // One column more than the limit is refused, naming it.
  sec_write_text(data, header + ",one_more\n");
  CHECK_THROWS_WITH(pumpsim::load_measurements(data.string()), Contains("the limit is 100000 columns"));
  fs::remove_all(dir);
}

TEST_CASE("Security: the no-slip-ceiling warning only when it is true", "[cli][security]") {
  // tau0_LL far above tau0: eq. (13) is far above its ceiling; the warning must not say "within 10 %".
  const ProgramRun high = run_pumpsim_args(words("predict --tau0-pa 28 --mu-pas 20.1 --tau0-ll-pa 5e4 --mu-ll-pas 2.2 "
                                                 "--diameter-mm 100 --length-m 50 --flow-m3h 20"));
  INFO(high.out);
  CHECK(high.exit_code == 0);
  CHECK_THAT(high.out, !Contains("within 10 % of the no-slip"));
  CHECK_THAT(high.out, Contains("above the no-slip Bingham ceiling") && Contains("exceeds the bulk's tau0"));
  // B1 at 15 m3/h is far below its ceiling: neither note.
  const ProgramRun b1 = run_pumpsim_args(words("predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50"));
  CHECK(b1.exit_code == 0);
  CHECK_THAT(b1.out, !Contains("ceiling"));
}

TEST_CASE("Security: a command-line word that is not UTF-8 is exit 2, nothing written", "[cli][security]") {
  const fs::path dir = scratch_dir("argv-utf8");
  const fs::path out = dir / "r\xff";
  const ProgramRun r = run_pumpsim_args({"validate", "--models", "kaplan", "--out", out.string()});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("not UTF-8"));
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST_CASE("Security: a non-UTF-8 byte is located with every line end the parser knows (fuzz_measurements)",
          "[cli][security]") {
  // Lone CR line ends: the byte 0xAE is on line 3, column 3.
  CHECK_THROWS_WITH(pumpsim::parse_csv("a,b\r1,2\r3,\xae\r", "f.csv"), Contains("f.csv:3:3:") && Contains("not UTF-8"));
  CHECK_THROWS_WITH(pumpsim::parse_csv("a,b\r\n1,2\r\n3,\xae\r\n", "f.csv"), Contains("f.csv:3:3:"));
}
