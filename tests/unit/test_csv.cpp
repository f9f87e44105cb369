// csv.hpp: the one splitting rule (trailing empty field, CRLF, empty lines),
// RFC 4180 quotes within a line, refused quotes naming line and column, and
// the header checks.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"

using Catch::Matchers::Contains;
using ilgap::parse_csv;
using ilgap::split_csv_record;

namespace {

using Fields = std::vector<std::string>;

Fields split(std::string_view line) { return split_csv_record(line, "f.csv", 7); }

std::string input_error(std::string_view line) {
  try {
    split(line);
  } catch (const ilgap::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("a trailing comma ends in an empty field, an empty line is one empty field", "[csv]") {
  CHECK(split("a,b,") == Fields{"a", "b", ""});
  CHECK(split("a,,b") == Fields{"a", "", "b"});
  CHECK(split(",") == Fields{"", ""});
  CHECK(split("") == Fields{""});
  CHECK(split("1.5,x") == Fields{"1.5", "x"});
}

TEST_CASE("CRLF lines read as LF lines, a final newline ends the last line", "[csv]") {
  using ilgap::csv_lines;
  CHECK(csv_lines("h\r\n1,2\r\n") == std::vector<std::string_view>{"h", "1,2"});
  CHECK(csv_lines("h\n1,2") == std::vector<std::string_view>{"h", "1,2"});
  CHECK(csv_lines("h\n\n1") == std::vector<std::string_view>{"h", "", "1"});
  CHECK(csv_lines("").empty());
  const auto crlf = parse_csv("a,b\r\n1,\r\n", "f.csv", "a,b");
  REQUIRE(crlf.records.size() == 1);
  CHECK(crlf.records[0].fields == Fields{"1", ""});
  CHECK(crlf.records[0].line == 2);
}

TEST_CASE("quoted fields follow RFC 4180 within a line", "[csv]") {
  CHECK(split("\"a,b\",c") == Fields{"a,b", "c"});
  CHECK(split("x,\"say \"\"hi\"\"\"") == Fields{"x", "say \"hi\""});
  CHECK(split("\"\",") == Fields{"", ""});
  // csv_quoted writes what split reads back.
  const std::string message = "LP \"tv\" failed, status 2\nsecond line";
  const auto fields = split("1," + ilgap::csv_quoted(message));
  CHECK(fields == Fields{"1", "LP \"tv\" failed, status 2 second line"});
}

TEST_CASE("a misplaced or unclosed quote is refused naming line and column", "[csv]") {
  CHECK_THAT(input_error("ab\"c,d"),
             Contains("f.csv: line 7, column 3: a quote inside an unquoted field"));
  CHECK_THAT(input_error("x,\"ab\"c"),
             Contains("f.csv: line 7, column 7: text after a closing quote"));
  CHECK_THAT(input_error("x,\"abc"), Contains("f.csv: line 7, column 3: quoted field not closed"));
}

TEST_CASE("a table's header and field counts are checked, naming the line", "[csv]") {
  const auto error = [](std::string_view text, std::string_view header) -> std::string {
    try {
      header.empty() ? parse_csv(text, "t.csv") : parse_csv(text, "t.csv", header);
    } catch (const ilgap::InputError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(error("", "a,b"), Contains("t.csv: empty file, expected the header \"a,b\""));
  CHECK_THAT(error("", ""), Contains("t.csv: empty file"));
  CHECK_THAT(error("a,c\n1,2\n", "a,b"),
             Contains("t.csv: line 1: expected the header \"a,b\", got \"a,c\""));
  CHECK_THAT(error("a,b\n1,2\n\n", ""),
             Contains("t.csv: line 3: expected 2 fields (a,b), got 1: \"\""));
  CHECK_THAT(error("a,b\n1,2,\n", ""), Contains("t.csv: line 2: expected 2 fields (a,b), got 3"));
  const auto table = parse_csv("a,b\n1,2\n3,4\n", "t.csv");
  CHECK(table.column("b", "t.csv") == 1);
  CHECK(table.records.at(1).fields == Fields{"3", "4"});
  CHECK_THROWS_WITH(table.column("c", "t.csv"), Contains("t.csv: line 1: no column c"));
}
