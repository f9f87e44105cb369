// ilgap.instance / load_instance / Instance: the paper's instances by name
// (the parameters of `ilgap instance`), instance files, and their tables as NumPy.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"

namespace ilgap::python {
namespace {

// The dense P_t(s' | s, a) of every step as an (H − 1, S, A, S) array.
py::array_t<double> dense_transitions(const TabularMDP& mdp) {
  const int steps = mdp.horizon() - 1, S = mdp.states(), A = mdp.actions();
  py::array_t<double> out({steps, S, A, S});
  std::fill_n(out.mutable_data(), out.size(), 0.0);
  auto view = out.mutable_unchecked<4>();
  for (int t = 0; t < steps; ++t)
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a)
        for (const auto& next : mdp.transitions(t).successors(s, a))
          view(t, s, a, next.state) = next.probability;
  return out;
}

// P_t in CSR layout, row s·A + a, as scipy.sparse.csr_matrix(*result) takes it:
// ((data, indices, indptr), (S·A, S)).
py::tuple csr_transitions(const TabularMDP& mdp, int t) {
  if (t < 0 || t >= mdp.horizon() - 1)
    throw InputError(fmt::format("t: {} out of range [0, {})", t, mdp.horizon() - 1));
  const TransitionKernel& kernel = mdp.transitions(t);
  const auto offsets = kernel.row_offsets();
  const auto entries = kernel.entries();
  py::array_t<double> data(static_cast<py::ssize_t>(entries.size()));
  py::array_t<std::int64_t> indices(static_cast<py::ssize_t>(entries.size()));
  py::array_t<std::int64_t> indptr(static_cast<py::ssize_t>(offsets.size()));
  for (std::size_t k = 0; k < entries.size(); ++k) {
    data.mutable_at(k) = entries[k].probability;
    indices.mutable_at(k) = entries[k].state;
  }
  for (std::size_t row = 0; row < offsets.size(); ++row)
    indptr.mutable_at(row) = static_cast<std::int64_t>(offsets[row]);
  return py::make_tuple(py::make_tuple(data, indices, indptr),
                        py::make_tuple(mdp.states() * mdp.actions(), mdp.states()));
}

py::array_t<double> reward_array(const TabularMDP& mdp) {
  py::array_t<double> out({mdp.horizon(), mdp.states(), mdp.actions()});
  auto view = out.mutable_unchecked<3>();
  for (int t = 0; t < mdp.horizon(); ++t)
    for (int s = 0; s < mdp.states(); ++s)
      for (int a = 0; a < mdp.actions(); ++a) view(t, s, a) = mdp.reward(t)(s, a);
  return out;
}

py::array_t<std::int64_t> expert_array(const TabularMDP& mdp) {
  py::array_t<std::int64_t> out({mdp.horizon(), mdp.states()});
  auto view = out.mutable_unchecked<2>();
  for (int t = 0; t < mdp.horizon(); ++t)
    for (int s = 0; s < mdp.states(); ++s) view(t, s) = mdp.expert_action(t, s);
  return out;
}

py::array_t<double> initial_array(const TabularMDP& mdp) {
  py::array_t<double> out(mdp.states());
  for (int s = 0; s < mdp.states(); ++s) out.mutable_at(s) = mdp.initial()(s);
  return out;
}

}  // namespace

void bind_instances(py::module_& m) {
  py::class_<TabularMDP, std::shared_ptr<TabularMDP>>(
      m, "Instance",
      "An immutable, validated tabular MDP with its deterministic expert (docs/formats.md)")
      .def_property_readonly("name", &TabularMDP::name)
      .def_property_readonly("horizon", &TabularMDP::horizon)
      .def_property_readonly("states", &TabularMDP::states)
      .def_property_readonly("actions", &TabularMDP::actions)
      .def_property_readonly("parameters", &TabularMDP::parameters,
                             "Provenance, e.g. the n and seed it was built for")
      .def_property_readonly("initial", &initial_array, "rho as an (S,) float64 array")
      .def("transitions", &dense_transitions,
           "P_t(s' | s, a) for t = 0 .. H-2 as a dense (H-1, S, A, S) float64 array")
      .def("transitions_csr", &csr_transitions, py::arg("t"),
           "P_t as ((data, indices, indptr), (S*A, S)), row s*A + a: "
           "scipy.sparse.csr_matrix(*instance.transitions_csr(t))")
      .def_property_readonly("rewards", &reward_array, "r_t(s, a) as an (H, S, A) float64 array")
      .def_property_readonly("expert", &expert_array,
                             "pi^E_t(s) as an (H, S) int64 array of actions")
      .def("to_json", [](const TabularMDP& mdp) { return instance_to_json(mdp).dump(); },
           "The instance file's JSON text")
      .def("save", [](const TabularMDP& mdp, const std::string& path) { write_instance(mdp, path); },
           py::arg("path"), "Writes the instance file (atomically)")
      .def("__repr__", [](const TabularMDP& mdp) {
        return fmt::format("<ilgap.Instance {} H={} S={} A={}>", mdp.name(), mdp.horizon(),
                           mdp.states(), mdp.actions());
      });

  m.def("instance_names", &instance_names, "Names accepted by ilgap.instance");
  m.def(
      "instance",
      [](const std::string& name, int n, int horizon, int states, int actions, std::uint64_t seed,
         int successors) {
        const InstanceParameters parameters{n, horizon, states, actions, seed};
        return std::make_shared<TabularMDP>(
            build_mdp(make_instance(name, parameters, successors)));
      },
      py::arg("name"), py::kw_only(), py::arg("n") = 100, py::arg("horizon") = 20,
      py::arg("states") = 0, py::arg("actions") = 0, py::arg("seed") = 0,
      py::arg("successors") = 0,
      "Builds a named instance as `ilgap instance NAME` does (0 states/actions: its default)");
  m.def(
      "load_instance",
      [](const std::string& path) { return std::make_shared<TabularMDP>(read_instance(path)); },
      py::arg("path"), "Reads and validates an instance file");
}

}  // namespace ilgap::python
