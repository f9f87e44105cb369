// ilgap.solve: BC, MM and RE on one instance and dataset with the exact gaps,
// as `ilgap solve` computes them (ilgap/solve.hpp), without the GIL.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ilgap/io.hpp"
#include "ilgap/solve.hpp"

namespace ilgap::python {
namespace {

py::dict to_dict(const Estimate& e) {
  py::dict out;
  out["gap"] = e.gap;
  out["worst_case_gap"] = e.worst_case_gap;
  out["estimation_error"] = optional_value(e.estimation_error);
  out["objective"] = optional_value(e.objective);
  out["lp_seconds"] = optional_value(e.lp_seconds);
  out["certificate_residual"] = optional_value(e.certificate_residual);
  out["policy"] = to_array(e.policy);
  out["occupancy"] = to_array(e.occupancy);
  out["target"] = e.target ? py::object(to_array(*e.target)) : py::object(py::none());
  return out;
}

py::dict solve(const TabularMDP& mdp, const Dataset& data,
               const std::vector<std::string>& algorithms, double split,
               const py::object& replay, std::uint64_t replay_seed,
               const std::string& second_term, const py::object& bc_fallback,
               const std::string& lp_solver) {
  SolveSettings settings;
  settings.algorithms = algorithms;
  settings.split = split;
  settings.replay = py::str(replay);  // "exact" or a count, as on the command line
  settings.replay_seed = replay_seed;
  settings.second_term = second_term;
  settings.fallback = py::str(bc_fallback);
  settings.lp_solver = lp_solver;
  std::vector<Estimate> estimates;
  {
    py::gil_scoped_release release;
    const Dataset checked = checked_dataset(mdp, data, "data");
    estimates = solve_estimators(mdp, expert_reference(mdp), checked, settings);
  }
  py::dict out;
  for (const auto& e : estimates) out[py::str(to_string(e.algorithm))] = to_dict(e);
  return out;
}

}  // namespace

void bind_solve(py::module_& m) {
  m.def("solve", &solve, py::arg("instance"), py::arg("data"), py::kw_only(),
        py::arg("algos") = std::vector<std::string>{"bc", "mm", "re"}, py::arg("split") = 0.5,
        py::arg("replay") = "exact", py::arg("replay_seed") = 0, py::arg("second_term") = "d2",
        py::arg("bc_fallback") = "uniform", py::arg("lp_solver") = "clp",
        "Runs the estimators on one dataset. Returns {algo: {gap, worst_case_gap, "
        "estimation_error, objective, lp_seconds, certificate_residual, policy, occupancy, "
        "target}}; policy, occupancy and target are (H, S, A) float64 arrays, absent values "
        "None. The options are `ilgap solve`'s (replay: 'exact' or a number of rollouts).");
}

}  // namespace ilgap::python
