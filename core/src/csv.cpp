// CSV records and quoting (csv.hpp).
#include "ilgap/csv.hpp"

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

[[noreturn]] void fail(std::string_view source, std::size_t line, std::size_t column,
                       std::string_view problem) {
  throw InputError(fmt::format("{}: line {}, column {}: {}", source, line, column, problem));
}

std::string header_text(const std::vector<std::string>& header) {
  std::string text;
  for (const auto& name : header) text += (text.empty() ? "" : ",") + name;
  return text;
}

}  // namespace

std::vector<std::string_view> csv_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const auto newline = text.find('\n');
    auto line = text.substr(0, newline);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    text = newline == std::string_view::npos ? std::string_view() : text.substr(newline + 1);
  }
  return lines;
}

std::vector<std::string> split_csv_record(std::string_view line, std::string_view source,
                                          std::size_t line_number) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    std::string field;
    if (i < line.size() && line[i] == '"') {
      const std::size_t open = i++;
      while (true) {
        if (i == line.size())
          fail(source, line_number, open + 1, "quoted field not closed on its line");
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          i += 2;
        } else if (line[i] == '"') {
          ++i;
          break;
        } else {
          field += line[i++];
        }
      }
      if (i < line.size() && line[i] != ',')
        fail(source, line_number, i + 1, "text after a closing quote (expected a comma)");
    } else {
      const auto end = std::min(line.find(',', i), line.size());
      field.assign(line.substr(i, end - i));
      if (const auto quote = field.find('"'); quote != std::string::npos)
        fail(source, line_number, i + quote + 1,
             "a quote inside an unquoted field (quote the whole field, doubling the quote)");
      i = end;
    }
    fields.push_back(std::move(field));
    if (i == line.size()) return fields;
    ++i;  // the comma: another field follows, empty if the line ends here
  }
}

std::size_t CsvTable::column(std::string_view name, std::string_view source) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(fmt::format("{}: line 1: no column {} in the header \"{}\"", source, name,
                               header_text(header)));
}

CsvTable parse_csv(std::string_view text, std::string_view source) {
  const auto lines = csv_lines(text);
  if (lines.empty()) throw InputError(fmt::format("{}: empty file, expected a header", source));
  CsvTable table;
  table.header = split_csv_record(lines[0], source, 1);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto fields = split_csv_record(lines[i], source, i + 1);
    if (fields.size() != table.header.size())
      throw InputError(fmt::format("{}: line {}: expected {} fields ({}), got {}: \"{}\"", source,
                                   i + 1, table.header.size(), lines[0], fields.size(), lines[i]));
    table.records.push_back({i + 1, std::move(fields)});
  }
  return table;
}

CsvTable parse_csv(std::string_view text, std::string_view source, std::string_view header) {
  const auto lines = csv_lines(text);
  if (lines.empty())
    throw InputError(fmt::format("{}: empty file, expected the header \"{}\"", source, header));
  if (lines[0] != header)
    throw InputError(fmt::format("{}: line 1: expected the header \"{}\", got \"{}\"", source,
                                 header, lines[0]));
  return parse_csv(text, source);
}

std::string csv_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"')
      out += "\"\"";
    else
      out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

}  // namespace ilgap
