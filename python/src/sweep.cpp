// ilgap.sweep / read_trials / read_summary: the rate sweeps run by the library
// the CLI's `ilgap sweep` runs (bit-identical trials.csv), without the GIL, and
// their result files read back as NumPy columns.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/trials_file.hpp"

namespace ilgap::python {
namespace {

py::dict report_dict(const SweepReport& report) {
  py::dict out;
  out["trials"] = report.trials;
  out["trials_resumed"] = report.trials_resumed;
  out["seconds"] = report.seconds;
  out["busy_seconds"] = report.busy_seconds;
  out["cpu_seconds"] = report.cpu_seconds;
  return out;
}

// `config` is a preset name or a JSON file (as for `ilgap sweep`), or with
// `is_text` a configuration's JSON text (the package passes a dict this way).
py::dict sweep(const std::string& config, bool is_text, const std::string& out, int threads,
               bool resume, bool progress) {
  if (threads < 1) throw InputError(fmt::format("threads: {} must be positive", threads));
  SweepRunOptions options;
  options.out = out;
  options.threads = threads;
  options.resume = resume;
  options.progress = progress;
  SweepReport report;
  {
    py::gil_scoped_release release;
    const SweepConfig parsed = is_text ? parse_sweep_config(parse_json(config, "config"), "config")
                                       : load_sweep_config(config, preset_dir());
    report = run_sweep(parsed, options);
  }
  return report_dict(report);
}

// trials.csv as {column: array}: strings for instance and estimator, int64 for
// the counts, float64 for the measurements (NaN where a row has no value).
py::dict read_trial_columns(const std::string& dir) {
  const std::vector<TrialRow> rows = read_trials(std::filesystem::path(dir) / "trials.csv");
  const auto size = static_cast<py::ssize_t>(rows.size());
  const auto column = [&](auto value) {
    using Value = decltype(value(rows.front()));
    py::array_t<Value> out(size);
    for (py::ssize_t k = 0; k < size; ++k) out.mutable_at(k) = value(rows[k]);
    return out;
  };
  const auto text = [&](auto value) {
    py::list out;
    for (const auto& row : rows) out.append(value(row));
    return py::module_::import("numpy").attr("array")(out, "str");
  };
  const auto optional = [](const std::optional<double>& v) { return v.value_or(std::nan("")); };
  py::dict out;
  if (rows.empty()) return out;
  out["instance"] = text([](const TrialRow& r) { return r.instance; });
  out["states"] = column([](const TrialRow& r) { return std::int64_t{r.states}; });
  out["actions"] = column([](const TrialRow& r) { return std::int64_t{r.actions}; });
  out["horizon"] = column([](const TrialRow& r) { return std::int64_t{r.horizon}; });
  out["n"] = column([](const TrialRow& r) { return std::int64_t{r.n}; });
  out["trial"] = column([](const TrialRow& r) { return std::int64_t{r.trial}; });
  out["estimator"] = text([](const TrialRow& r) { return to_string(r.estimator); });
  out["gap"] = column([](const TrialRow& r) { return r.gap; });
  out["worst_case_gap"] = column([](const TrialRow& r) { return r.worst_case_gap; });
  out["estimation_error"] = column([&](const TrialRow& r) { return optional(r.estimation_error); });
  out["objective"] = column([&](const TrialRow& r) { return optional(r.objective); });
  out["certificate_residual"] =
      column([&](const TrialRow& r) { return optional(r.certificate_residual); });
  out["theory_rate"] = column([](const TrialRow& r) { return r.theory_rate; });
  out["bound"] = column([](const TrialRow& r) { return r.bound; });
  return out;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("_sweep", &sweep, py::arg("config"), py::arg("is_text"), py::arg("out"),
        py::arg("threads"), py::arg("resume"), py::arg("progress"));
  m.def("_read_trials", &read_trial_columns, py::arg("dir"));
  m.def(
      "_read_summary_text",
      [](const std::string& dir) {
        return read_json_file(std::filesystem::path(dir) / "summary.json").dump();
      },
      py::arg("dir"));
  m.def("data_dir", [] { return data_dir().string(); },
        "The directory of ilgap's shipped presets and walker data (ILGAP_DATA_DIR overrides)");
}

}  // namespace ilgap::python
