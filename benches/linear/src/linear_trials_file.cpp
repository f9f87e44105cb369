// trials.csv of a linear sweep (linear_sweep.hpp): one column list drives the
// header, the writer and the parser, so that they cannot drift apart.
#include <charconv>
#include <cstdint>
#include <variant>

#include <fmt/format.h>

#include "ilgap/append_file.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/linear_sweep.hpp"

namespace ilgap {
namespace {

using Row = LinearTrialRow;
using Field = std::variant<int& (*)(Row&), std::uint64_t& (*)(Row&), double& (*)(Row&),
                           std::optional<double>& (*)(Row&)>;
struct Column {
  const char* name;
  Field field;
};

// The columns in file order.
const std::vector<Column>& columns() {
  static const std::vector<Column> list = {
      {"dimension", +[](Row& r) -> int& { return r.dimension; }},
      {"horizon", +[](Row& r) -> int& { return r.horizon; }},
      {"n", +[](Row& r) -> int& { return r.n; }},
      {"trial", +[](Row& r) -> int& { return r.trial; }},
      {"seed", +[](Row& r) -> std::uint64_t& { return r.seed; }},
      {"bc_gap", +[](Row& r) -> double& { return r.outcome.bc_gap; }},
      {"bc_parameter_error", +[](Row& r) -> double& { return r.outcome.bc_parameter_error; }},
      {"bc_angle", +[](Row& r) -> double& { return r.outcome.bc_angle; }},
      {"bc_disagreement", +[](Row& r) -> double& { return r.outcome.bc_disagreement; }},
      {"re_estimation_error", +[](Row& r) -> double& { return r.outcome.re_estimation_error; }},
      {"re_gap", +[](Row& r) -> std::optional<double>& { return r.outcome.re_gap; }},
      {"re_objective", +[](Row& r) -> std::optional<double>& { return r.outcome.re_objective; }},
      {"re_unmasked", +[](Row& r) -> double& { return r.outcome.re_unmasked; }},
      {"re_epsilon", +[](Row& r) -> double& { return r.outcome.re_epsilon; }},
      {"re_parameter_error", +[](Row& r) -> double& { return r.outcome.re_parameter_error; }},
      {"re_agreement_violations",
       +[](Row& r) -> double& { return r.outcome.re_agreement_violations; }},
      {"mm_estimation_error", +[](Row& r) -> double& { return r.outcome.mm_estimation_error; }},
      {"mm_gap", +[](Row& r) -> std::optional<double>& { return r.outcome.mm_gap; }},
      {"mm_objective", +[](Row& r) -> std::optional<double>& { return r.outcome.mm_objective; }},
      {"weak_margin_mu", +[](Row& r) -> double& { return r.weak_margin_mu; }},
      {"re_estimation_error_l2",
       +[](Row& r) -> double& { return r.outcome.re_estimation_error_l2; }},
      {"mm_estimation_error_l2",
       +[](Row& r) -> double& { return r.outcome.mm_estimation_error_l2; }},
      {"expert_value", +[](Row& r) -> double& { return r.outcome.expert_value; }},
      {"bc_worst_case_gap", +[](Row& r) -> double& { return r.outcome.bc_worst_case_gap; }},
      {"re_worst_case_gap",
       +[](Row& r) -> std::optional<double>& { return r.outcome.re_worst_case_gap; }},
      {"mm_worst_case_gap",
       +[](Row& r) -> std::optional<double>& { return r.outcome.mm_worst_case_gap; }},
  };
  return list;
}

template <class T>
bool parse_number(const std::string& text, T& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

const std::string& linear_trials_header() {
  static const std::string header = [] {
    std::string h;
    for (const auto& c : columns()) {
      if (!h.empty()) h += ',';
      h += c.name;
    }
    return h;
  }();
  return header;
}

std::string format_linear_trial_row(const LinearTrialRow& row) {
  Row& r = const_cast<Row&>(row);  // the accessors only read here
  std::string line;
  for (const auto& c : columns()) {
    if (!line.empty()) line += ',';
    std::visit(
        [&](auto field) {
          const auto& value = field(r);
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (value) line += fmt::format("{:.17g}", *value);
          } else if constexpr (std::is_same_v<T, double>) {
            line += fmt::format("{:.17g}", value);
          } else {
            line += fmt::format("{}", value);
          }
        },
        c.field);
  }
  return line + "\n";
}

namespace {

// One row's fields, one per column; InputError naming the file, line and column.
LinearTrialRow linear_trial_row(const std::vector<std::string>& cells, const std::string& source,
                                std::size_t line_number) {
  const auto& list = columns();
  if (cells.size() != list.size())
    throw InputError(fmt::format("{}: line {}: expected {} fields, got {}", source, line_number,
                                 list.size(), cells.size()));
  Row row;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string& text = cells[k];
    const bool ok = std::visit(
        [&](auto field) {
          auto& value = field(row);
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (text.empty()) return true;
            double v = 0;
            if (!parse_number(text, v)) return false;
            value = v;
            return true;
          } else {
            return parse_number(text, value);
          }
        },
        list[k].field);
    if (!ok)
      throw InputError(fmt::format("{}: line {}: {}: '{}' is not a number", source, line_number,
                                   list[k].name, text));
  }
  return row;
}

}  // namespace

LinearTrialRow parse_linear_trial_row(std::string_view line, const std::string& source,
                                      std::size_t line_number) {
  return linear_trial_row(split_csv_record(line, source, line_number), source, line_number);
}

std::vector<LinearTrialRow> read_linear_trials(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  check_rows(text, path);
  const CsvTable csv = parse_csv(text, path.string(), linear_trials_header());
  std::vector<LinearTrialRow> rows;
  for (const CsvRecord& record : csv.records)
    rows.push_back(linear_trial_row(record.fields, path.string(), record.line));
  return rows;
}

}  // namespace ilgap
