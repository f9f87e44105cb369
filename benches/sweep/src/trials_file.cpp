#include "ilgap/trials_file.hpp"

#include <charconv>

#include <fmt/format.h>

#include "ilgap/append_file.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace ilgap {
namespace {

std::string optional_cell(const std::optional<double>& value) {
  return value ? fmt::format("{:.17g}", *value) : std::string();
}

// One row's 14 fields; InputError naming the file, line and field.
TrialRow trial_row(const std::vector<std::string>& cells, const std::string& source,
                   std::size_t line_number) {
  auto fail = [&](const std::string& problem) -> void {
    throw InputError(fmt::format("{}: line {}: {}", source, line_number, problem));
  };
  if (cells.size() != 14) fail(fmt::format("expected 14 fields, got {}", cells.size()));
  auto integer = [&](std::size_t k) {
    int value = 0;
    const auto& c = cells[k];
    const auto [end, error] = std::from_chars(c.data(), c.data() + c.size(), value);
    if (error != std::errc() || end != c.data() + c.size())
      fail(fmt::format("field {}: '{}' is not an integer", k + 1, c));
    return value;
  };
  auto number = [&](std::size_t k) -> std::optional<double> {
    const auto& c = cells[k];
    if (c.empty()) return std::nullopt;
    double value = 0;
    const auto [end, error] = std::from_chars(c.data(), c.data() + c.size(), value);
    if (error != std::errc() || end != c.data() + c.size())
      fail(fmt::format("field {}: '{}' is not a number", k + 1, c));
    return value;
  };
  auto required = [&](std::size_t k) {
    const auto value = number(k);
    if (!value) fail(fmt::format("field {} is empty", k + 1));
    return *value;
  };
  TrialRow row;
  row.instance = cells[0];
  row.states = integer(1);
  row.actions = integer(2);
  row.horizon = integer(3);
  row.n = integer(4);
  row.trial = integer(5);
  try {
    row.estimator = parse_algorithm(cells[6]);
  } catch (const InputError& e) {
    fail(e.what());
  }
  row.gap = required(7);
  row.worst_case_gap = required(8);
  row.estimation_error = number(9);
  row.objective = number(10);
  row.certificate_residual = number(11);
  row.theory_rate = required(12);
  row.bound = required(13);
  return row;
}

}  // namespace

std::string format_trial_row(const TrialRow& r) {
  return fmt::format("{},{},{},{},{},{},{},{:.17g},{:.17g},{},{},{},{:.17g},{:.17g}\n", r.instance,
                     r.states, r.actions, r.horizon, r.n, r.trial, to_string(r.estimator), r.gap,
                     r.worst_case_gap, optional_cell(r.estimation_error),
                     optional_cell(r.objective), optional_cell(r.certificate_residual),
                     r.theory_rate, r.bound);
}

TrialRow parse_trial_row(std::string_view line, const std::string& source,
                         std::size_t line_number) {
  return trial_row(split_csv_record(line, source, line_number), source, line_number);
}

std::vector<TrialRow> read_trials(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  check_rows(text, path);
  const CsvTable csv = parse_csv(text, path.string(), kTrialsHeader);
  std::vector<TrialRow> rows;
  for (const CsvRecord& record : csv.records)
    rows.push_back(trial_row(record.fields, path.string(), record.line));
  return rows;
}

}  // namespace ilgap
