#pragma once
// CSV: the one reading rule and the one quoting rule of every file ilgap reads
// or writes (datasets, the sweeps' trials.csv, timings.csv and failures.csv,
// the walkers' curves.csv and phase.csv).
//  - A record is one line. A line ends at '\n'; a '\r' before it is dropped, so
//    CRLF files read as LF ones. A final newline ends the last line rather than
//    starting an empty one.
//  - Fields are separated by commas: a line with k commas outside quotes has
//    k + 1 fields. A trailing comma therefore ends in an empty field, and an
//    empty line is a record of one empty field (which a format's field count
//    then refuses, naming the line).
//  - Quoting is RFC 4180's within a line: a field that starts with '"' runs to
//    the next '"' not doubled, "" inside it standing for one '"', and a comma
//    or the end of the line must follow. A '"' inside an unquoted field, text
//    after a closing quote, or a quoted field still open at the end of its line
//    is an InputError naming the line and column. Only failures.csv quotes
//    (its free-text message, through csv_quoted); no writer puts a newline in a
//    field, so a record never spans lines.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ilgap {

// The lines of `text` without their terminators (the rule above).
std::vector<std::string_view> csv_lines(std::string_view text);

// The fields of one record, `line` (without its terminator), which is line
// `line_number` of the file `source` (for errors).
std::vector<std::string> split_csv_record(std::string_view line, std::string_view source,
                                          std::size_t line_number);

struct CsvRecord {
  std::size_t line = 0;  // 1-based, the header being line 1
  std::vector<std::string> fields;
};

// A file as a header and its records, every record with as many fields as the
// header: InputError "SOURCE: line L: expected K fields (HEADER), got M: "TEXT""
// otherwise, and "SOURCE: empty file, expected a header" for no line at all.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<CsvRecord> records;
  // The index of column `name`; InputError naming `source` if there is none.
  std::size_t column(std::string_view name, std::string_view source) const;
};
CsvTable parse_csv(std::string_view text, std::string_view source);
// The same for a format with a fixed header: the first line must be `header`
// exactly ("SOURCE: line 1: expected the header "H", got "X"").
CsvTable parse_csv(std::string_view text, std::string_view source, std::string_view header);

// `text` as one quoted field: in double quotes, each '"' doubled, and each
// newline (which a record cannot hold) as a space.
std::string csv_quoted(std::string_view text);

}  // namespace ilgap
