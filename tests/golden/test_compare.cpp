// The golden comparison itself: what it lets through and what it names.
#include <catch2/catch.hpp>

#include "tests/golden/golden.hpp"

using namespace pumpsim::golden;

TEST_CASE("Golden compare: a JSON number outside the tolerance is named by file, path and both values", "[golden]") {
  const std::string stored = R"({"a": {"b": [1.0, 2.0]}, "wall_time_s": 3.0})";
  const Tolerance t{1e-9, 0};
  CHECK(compare_json_text("f.json", stored, R"({"a": {"b": [1.0, 2.0]}, "wall_time_s": 99.0})", t).empty());
  CHECK(compare_json_text("f.json", stored, R"({"a": {"b": [1.0, 2.000000001]}, "wall_time_s": 3.0})", t).empty());
  const auto d = compare_json_text("f.json", stored, R"({"a": {"b": [1.0, 2.00001]}, "wall_time_s": 3.0})", t);
  REQUIRE(d.size() == 1);
  CHECK_THAT(d[0], Catch::StartsWith("f.json: /a/b[1]: stored 2, now 2.0000100000000001"));
  CHECK_THAT(d[0], Catch::Contains("relative 5e-06"));
}

TEST_CASE("Golden compare: missing, added and retyped JSON fields and changed strings are differences", "[golden]") {
  const Tolerance t{1e-9, 0};
  const std::string stored = R"({"x": 1, "s": "yield_wall_stress", "n": null, "v": [1, 2]})";
  const auto d = compare_json_text("f.json", stored, R"({"s": "layer_thickness", "n": 0.5, "v": [1], "y": 2})", t);
  REQUIRE(d.size() == 5);
  CHECK(d[0] == "f.json: /n: stored null, now 0.5");
  CHECK(d[1] == "f.json: /s: stored \"yield_wall_stress\", now \"layer_thickness\"");
  CHECK(d[2] == "f.json: /v: stored 2 entries, now 1");
  CHECK(d[3] == "f.json: /x: stored 1, missing now");
  CHECK(d[4] == "f.json: /y: not in the stored file, now 2");
}

TEST_CASE("Golden compare: a long text is shown around its first difference", "[golden]") {
  const std::string a(100, 'x'), b = std::string(60, 'x') + "y" + std::string(39, 'x');
  const auto d = compare_json_text("f.json", "{\"s\": \"" + a + "\"}", "{\"s\": \"" + b + "\"}", {1e-9, 0});
  REQUIRE(d.size() == 1);
  CHECK_THAT(d[0], Catch::StartsWith("f.json: /s: differs from character 61: stored \"...xxx"));
  CHECK_THAT(d[0], Catch::Contains("now \"..." + std::string(30, 'x') + "y"));
}

TEST_CASE("Golden compare: the absolute part of the tolerance, and zero against a tiny number", "[golden]") {
  CHECK_FALSE(compare_json_text("f.json", R"({"x": 0})", R"({"x": 1e-20})", {1e-9, 0}).empty());
  CHECK(compare_json_text("f.json", R"({"x": 0})", R"({"x": 1e-20})", {1e-9, 1e-15}).empty());
}

TEST_CASE("Golden compare: a CSV cell may move by one unit of its last printed digit, not more", "[golden]") {
  CHECK(last_digit_unit("0.0312") == Approx(1e-4));
  CHECK(last_digit_unit("5.364517e-04") == Approx(1e-10));
  CHECK(last_digit_unit("12") == 1);
  CHECK(last_digit_unit("-66.77") == Approx(0.01));
  CHECK(last_digit_unit("B1") == 0);
  const std::string stored = "# note\nid,p_Pa,stage\nA1,1441.71,settle\nA2,0.5,flow\n";
  const Tolerance t{1e-9, 0};
  CHECK(compare_csv_text("p.csv", stored, "id,p_Pa,stage\nA1,1441.72,settle\nA2,0.5,flow\n", t).empty());
  const auto d = compare_csv_text("p.csv", stored, "id,p_Pa,stage\nA1,1441.73,settle\nA2,0.5,flow\n", t);
  REQUIRE(d.size() == 1);
  CHECK_THAT(d[0], Catch::StartsWith("p.csv: row 1 (id A1), column p_Pa: stored 1441.71"));
  CHECK_THAT(d[0], Catch::Contains("(printed 1441.71 and 1441.73)"));
  const auto text = compare_csv_text("p.csv", stored, "id,p_Pa,stage\nA1,1441.71,flow\n", t);
  REQUIRE(text.size() == 2);
  CHECK(text[0] == "p.csv: stored 2 rows, now 1");
  CHECK(text[1] == "p.csv: row 1 (id A1), column stage: stored \"settle\", now \"flow\"");
  const auto header = compare_csv_text("p.csv", stored, "id,p_MPa,stage\nA1,1441.71,settle\n", t);
  REQUIRE(header.size() == 1);
  CHECK(header[0] == "p.csv: header: stored id,p_Pa,stage, now id,p_MPa,stage");
}

TEST_CASE("Golden compare: paths are replaced, a program runs from an argument vector", "[golden]") {
  CHECK(replace_all("/r/data/x.csv and /r/y", "/r", "<repo>") == "<repo>/data/x.csv and <repo>/y");
  CHECK(replace_all("aaa", "a", "aa") == "aaaaaa");
  // An argument with a space and a quote reaches the program as one word (no shell in between).
  const auto run = spawn("/bin/echo", {"a b", "'c'"}, {}, "");
  CHECK(run.exit_code == 0);
  CHECK(run.output == "a b 'c'\n");
  const auto env = spawn("/usr/bin/env", {}, {"PUMPSIM_GOLDEN_PROBE=1"}, "");
  CHECK_THAT(env.output, Catch::Contains("PUMPSIM_GOLDEN_PROBE=1\n"));
  CHECK(spawn("/nonexistent/program", {}, {}, "").exit_code != 0);
}
