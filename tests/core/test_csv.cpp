#include <catch2/catch.hpp>

#include "src/core/errors.hpp"
#include "src/io/csv.hpp"
#include "src/io/number.hpp"

using namespace pumpsim;

namespace {
TableSchema small_schema() {
  TableSchema s;
  s.what = "test table";
  s.key_columns = {"id"};
  ColumnSpec id;
  id.name = "id";
  id.type = ColumnType::Text;
  ColumnSpec d;
  d.name = "diameter_mm";
  d.min = 0;
  d.min_exclusive = true;
  s.columns = {id, d};
  return s;
}

Diagnostic first_error(const std::string& text, const TableSchema& schema) {
  try {
    check_table(parse_csv(text, "t.csv"), schema);
  } catch (const InputError& e) {
    return e.diagnostics().front();
  }
  FAIL("the table was accepted");
  return {};
}
}  // namespace

TEST_CASE("Numbers: strict parsing rejects garbage, nan, inf and hex", "[io]") {
  CHECK(parse_number("15") == 15.0);
  CHECK(parse_number(" -2.5e3 ") == -2500.0);
  CHECK(parse_number(".5") == 0.5);
  CHECK_FALSE(parse_number("15x"));
  CHECK_FALSE(parse_number("nan"));
  CHECK_FALSE(parse_number("inf"));
  CHECK_FALSE(parse_number("-inf"));
  CHECK_FALSE(parse_number("0x10"));
  CHECK_FALSE(parse_number("1e400"));
  CHECK_FALSE(parse_number(""));
  CHECK_FALSE(parse_number("."));
  CHECK(parse_number_with_unit("15 m3/h", "m3/h") == 15.0);
  CHECK(parse_number_with_unit("15m3/h", "m3/h") == 15.0);
  CHECK_FALSE(parse_number_with_unit("15 mm", "m3/h"));
}

TEST_CASE("CSV: quoted fields, comments and columns are located", "[io]") {
  const auto t = parse_csv("# note\nid,source\n a , \"Table 7, test row\"\n", "x.csv");
  REQUIRE(t.rows.size() == 1);
  CHECK(t.header_line == 2);
  CHECK(t.rows[0].line == 3);
  CHECK(t.rows[0].fields[0].text == "a");
  CHECK(t.rows[0].fields[1].text == "Table 7, test row");
  CHECK(t.rows[0].fields[1].column == 5);
}

TEST_CASE("CSV: each class of bad input is rejected with file, line and column", "[io]") {
  const auto schema = small_schema();
  SECTION("empty file") {
    CHECK_THROWS_AS(parse_csv("", "t.csv"), InputError);
    CHECK_THROWS_AS(parse_csv("# only a comment\n\n", "t.csv"), InputError);
  }
  SECTION("no data rows") { CHECK(first_error("id,diameter_mm\n", schema).message.find("no data rows") != std::string::npos); }
  SECTION("missing required column") {
    const auto d = first_error("id\nx\n", schema);
    CHECK(d.line == 1);
    CHECK(d.message.find("missing required column 'diameter_mm'") != std::string::npos);
  }
  SECTION("unknown column") {
    const auto d = first_error("id,diameter_mm,colour\nx,100,red\n", schema);
    CHECK(d.column == 16);
    CHECK(d.message.find("unknown column 'colour'") != std::string::npos);
  }
  SECTION("non-numeric value") {
    const auto d = first_error("id,diameter_mm\nx,abc\n", schema);
    CHECK(d.file == "t.csv");
    CHECK(d.line == 2);
    CHECK(d.column == 3);
    CHECK(d.message.find("expected a number > 0") != std::string::npos);
  }
  SECTION("out-of-range value: zero diameter") {
    const auto d = first_error("id,diameter_mm\nx,0\n", schema);
    CHECK(d.line == 2);
    CHECK(d.message.find("got '0'") != std::string::npos);
  }
  SECTION("duplicate id") {
    const auto d = first_error("id,diameter_mm\nx,1\ny,2\nx,3\n", schema);
    CHECK(d.line == 4);
    CHECK(d.message.find("already used on line 2") != std::string::npos);
  }
  SECTION("wrong number of fields") {
    try {
      parse_csv("id,diameter_mm\nx,1,2\n", "t.csv");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(e.diagnostics().front().line == 2);
    }
  }
  SECTION("unclosed quote") { CHECK_THROWS_AS(parse_csv("id,diameter_mm\n\"x,1\n", "t.csv"), InputError); }
}
