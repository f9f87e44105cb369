// ilgap.bounds: the paper's theory evaluated exactly (bounds/include/ilgap):
// the rates, Lemma 7's probabilities, missing mass, the L1 error of an
// empirical distribution and Theorem main's terms, as `ilgap bounds` reports them.
#include <pybind11/stl.h>

#include <Eigen/Dense>
#include <cmath>

#include "bindings.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/theory.hpp"

namespace ilgap::python {
namespace {

py::dict rates(double states, double horizon, double n, double delta) {
  py::dict out;
  for (const auto rate : {Rate::bc, Rate::mm, Rate::re, Rate::re_estimation}) {
    py::dict r;
    r["label"] = rate_label(rate);
    r["value"] = rate_value(rate, states, horizon, n);
    r["saturated"] = rate_saturated(rate, states, horizon, n);
    r["alpha"] = rate_alpha(rate);
    r["beta"] = rate_beta(rate);
    out[py::str(to_string(rate))] = r;
  }
  out["re_tabular_bound"] = re_tabular_bound(states, horizon, n, delta);
  return out;
}

py::dict lemma7(int n, double delta_multiplier) {
  const Lemma7Probabilities p = lemma7_probabilities(n, delta_multiplier);
  py::dict out;
  out["n"] = p.n;
  out["delta_multiplier"] = p.delta_multiplier;
  out["e2_max_count"] = p.e2_max_count;
  out["e3_max_count"] = p.e3_max_count;
  out["E1"] = p.e1;
  out["E2"] = p.e2;
  out["E3"] = p.e3;
  out["E2&E3"] = p.e2_e3;
  out["E1&E2&E3"] = p.e1_e2_e3;
  return out;
}

py::dict missing_mass(const TabularMDP& mdp, int n) {
  const MissingMassReport report = missing_mass_report(mdp, n);
  py::dict out;
  out["expected"] = py::array_t<double>(static_cast<py::ssize_t>(report.expected.size()),
                                        report.expected.data());
  out["support"] = py::array_t<long>(static_cast<py::ssize_t>(report.support.size()),
                                     report.support.data());
  out["bound"] =
      py::array_t<double>(static_cast<py::ssize_t>(report.bound.size()), report.bound.data());
  out["total"] = report.total;
  out["bound_total"] = report.bound_total;
  return out;
}

// The uniform distribution on `states` atoms when `probabilities` is None.
py::dict l1_error(const std::optional<std::vector<double>>& probabilities,
                  std::optional<int> states, int n) {
  if (probabilities.has_value() == states.has_value())
    throw InputError("l1-error: give exactly one of states and probabilities");
  const int atoms = states ? *states : static_cast<int>(probabilities->size());
  const double expected =
      states ? expected_l1_error_uniform(*states, n)
             : expected_l1_error(Eigen::Map<const Eigen::VectorXd>(
                                     probabilities->data(),
                                     static_cast<Eigen::Index>(probabilities->size())),
                                 n);
  py::dict out;
  out["states"] = atoms;
  out["n"] = n;
  out["expected_l1_error"] = expected;
  out["expected_tv"] = expected / 2.0;
  out["han_bound"] = han_l1_bound(atoms, n);
  out["uniform_asymptote"] =
      states ? py::object(py::float_(uniform_l1_asymptote(atoms, n))) : py::object(py::none());
  return out;
}

py::dict theorem_main(const TabularMDP& mdp, const Dataset& data, double split, double delta,
                      std::optional<double> log_fmax, int n_rep) {
  const TheoremMainReport r = theorem_main_report(mdp, data, split, n_rep, log_fmax, delta);
  py::dict out;
  out["n"] = data.size();
  out["d1"] = r.d1_size;
  out["replay_rollouts"] = n_rep == 0 ? py::object(py::float_(HUGE_VAL)) : py::object(py::int_(n_rep));
  out["log_fmax"] = r.parameters.log_fmax;
  out["delta"] = delta;
  out["log_factor"] = r.terms.log_factor;
  out["L1"] = r.terms.l1;
  out["L2"] = r.terms.l2;
  out["L3"] = r.terms.l3;
  out["tail"] = r.terms.tail;
  out["total"] = r.terms.total();
  out["non_membership"] = r.terms.non_membership;
  out["expected_missing_mass_d1"] = r.expected_missing_mass_d1;
  out["re_tabular_bound"] = r.re_tabular_bound;
  return out;
}

}  // namespace

void bind_bounds(py::module_& m) {
  auto b = m.def_submodule("bounds", "The paper's theory evaluated exactly (docs/bounds.md)");
  b.def("rates", &rates, py::arg("states"), py::arg("horizon"), py::arg("n"),
        py::arg("delta") = 0.05,
        "The BC, MM, RE and RE-estimation rates (no constants) with label, value, saturated, "
        "alpha, beta; and Theorem RE-tabular's bound");
  b.def("rate", [](const std::string& name, double S, double H, double N) {
    return rate_value(parse_rate(name), S, H, N);
  }, py::arg("name"), py::arg("states"), py::arg("horizon"), py::arg("n"),
        "One rate ('bc', 'mm', 're', 're-estimation') at S, H, N");
  b.def("lemma7", &lemma7, py::arg("n"), py::arg("delta_multiplier") = 2.0,
        "Lemma 7's exact Pr(E1), Pr(E2), Pr(E3), Pr(E2&E3), Pr(E1&E2&E3) on mm-lower-bound");
  b.def("missing_mass", &missing_mass, py::arg("instance"), py::arg("n"),
        "Expected missing mass of n samples of the expert's state marginal per step "
        "(expected, support, bound arrays of length H) and the totals");
  b.def("missing_mass_bound", &missing_mass_bound, py::arg("support_size"), py::arg("n"),
        "S/(e n)");
  b.def("l1_error", &l1_error, py::arg("probabilities") = py::none(), py::kw_only(),
        py::arg("states") = py::none(), py::arg("n"),
        "Exact E||p_n - p||_1 for n samples (give probabilities or states for the uniform), "
        "beside Han et al.'s bound and the uniform asymptote");
  b.def("theorem_main", &theorem_main, py::arg("instance"), py::arg("data"),
        py::kw_only(), py::arg("split") = 0.5, py::arg("delta") = 0.05,
        py::arg("log_fmax") = py::none(), py::arg("n_rep") = 0,
        "Theorem main's L1, L2, L3 for the tabular oracle and BC on D1, beside Theorem "
        "RE-tabular's bound (n_rep = 0: N_rep = infinity)");
  b.def("re_tabular_bound", &re_tabular_bound, py::arg("states"), py::arg("horizon"),
        py::arg("n"), py::arg("delta") = 0.05);
}

}  // namespace ilgap::python
