// ilgap.sample / dataset / load_dataset / Dataset: expert datasets as (N, H, 2)
// int64 arrays of (state, action), checked as the CSV reader checks a file.
#include <fmt/format.h>

#include <limits>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ilgap/dataset.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::python {
namespace {

py::array_t<std::int64_t> trajectories(const Dataset& data) {
  py::array_t<std::int64_t> out({data.size(), data.horizon(), 2});
  auto view = out.mutable_unchecked<3>();
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t) {
      view(i, t, 0) = data.state(i, t);
      view(i, t, 1) = data.action(i, t);
    }
  return out;
}

std::string shape_text(const py::array& array) {
  std::string text;
  for (py::ssize_t k = 0; k < array.ndim(); ++k)
    text += (k == 0 ? "" : ", ") + std::to_string(array.shape(k));
  return "(" + text + (array.ndim() == 1 ? ",)" : ")");
}

// A user's (N, H, 2) integer array as a dataset of `mdp`. Shape and type
// errors name the field; the rest is checked_dataset's, as for a CSV file.
Dataset dataset_from_array(const TabularMDP& mdp, const py::array& array) {
  constexpr const char* kField = "trajectories";
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(fmt::format("{}: dtype {} is not an integer type", kField,
                                 py::str(array.dtype()).cast<std::string>()));
  if (array.ndim() != 3 || array.shape(1) != mdp.horizon() || array.shape(2) != 2)
    throw InputError(fmt::format("{}: shape {} is not (N, {}, 2) (N trajectories of H = {} "
                                 "(state, action) pairs)",
                                 kField, shape_text(array), mdp.horizon(), mdp.horizon()));
  const auto values = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>(array);
  const auto view = values.unchecked<3>();
  const auto n = static_cast<int>(array.shape(0)), horizon = mdp.horizon();
  std::vector<int> states, actions;
  states.reserve(static_cast<std::size_t>(n) * horizon);
  actions.reserve(states.capacity());
  const auto narrow = [&](std::int64_t value, int i, int t, const char* what) {
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
      throw InputError(
          fmt::format("{}: trajectory {}, t {}: {} {} out of range", kField, i, t, what, value));
    return static_cast<int>(value);
  };
  for (int i = 0; i < n; ++i)
    for (int t = 0; t < horizon; ++t) {
      states.push_back(narrow(view(i, t, 0), i, t, "state"));
      actions.push_back(narrow(view(i, t, 1), i, t, "action"));
    }
  return checked_dataset(mdp, Dataset(horizon, std::move(states), std::move(actions)), kField);
}

}  // namespace

void bind_data(py::module_& m) {
  py::class_<Dataset>(m, "Dataset", "N expert trajectories of length H (immutable)")
      .def_property_readonly("size", &Dataset::size, "N")
      .def_property_readonly("horizon", &Dataset::horizon, "H")
      .def("__len__", &Dataset::size)
      .def_property_readonly("trajectories", &trajectories,
                             "(N, H, 2) int64 array: [i, t] = (state, action)")
      .def("slice", &Dataset::slice, py::arg("begin"), py::arg("end"),
           "Trajectories [begin, end)")
      .def("to_csv", &dataset_to_csv, "The dataset file's CSV text")
      .def("save", [](const Dataset& data, const std::string& path) { write_dataset(data, path); },
           py::arg("path"), "Writes the dataset CSV (atomically)")
      .def("__eq__", &Dataset::operator==)
      .def("__repr__", [](const Dataset& data) {
        return fmt::format("<ilgap.Dataset N={} H={}>", data.size(), data.horizon());
      });

  m.def(
      "sample",
      [](const TabularMDP& mdp, int n, std::uint64_t seed, int trial) {
        if (n < 1) throw InputError(fmt::format("n: {} must be positive", n));
        if (trial < 0) throw InputError(fmt::format("trial: {} must be non-negative", trial));
        Rng rng(trial_seed(seed, stream_key(mdp), n, mdp.horizon(), trial));
        return sample_dataset(mdp, n, rng);
      },
      py::arg("instance"), py::arg("n"), py::kw_only(), py::arg("seed") = 0, py::arg("trial") = 0,
      "N expert trajectories from the stream trial_seed(seed, stream_key, N, H, trial): "
      "`ilgap sample` and a sweep's trial `trial` draw the same dataset");
  m.def("dataset", &dataset_from_array, py::arg("instance"), py::arg("trajectories"),
        "A dataset from an (N, H, 2) integer array of (state, action), checked against the "
        "instance as a dataset file is (InputError naming `trajectories`)");
  m.def(
      "load_dataset",
      [](const TabularMDP& mdp, const std::string& path) { return read_dataset(path, mdp); },
      py::arg("instance"), py::arg("path"), "Reads a dataset CSV and checks it fits the instance");
}

}  // namespace ilgap::python
