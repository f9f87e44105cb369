// ilgap._ilgap: the compiled half of the Python package `ilgap` (python/ilgap).
// ilgap's errors become ilgap.InputError, ilgap.SolverError and ilgap.IoError
// with the CLI's one-line messages.
#include <string>

#include "bindings.hpp"
#include "ilgap/errors.hpp"

namespace ilgap::python {

py::array_t<double> to_array(const StepMatrices& tables) {
  py::array_t<double> out({tables.horizon(), tables.states(), tables.actions()});
  auto view = out.mutable_unchecked<3>();
  for (int t = 0; t < tables.horizon(); ++t)
    for (int s = 0; s < tables.states(); ++s)
      for (int a = 0; a < tables.actions(); ++a) view(t, s, a) = tables(t, s, a);
  return out;
}

namespace {

// As the CLI prints it: scripts and notebooks read one line.
std::string one_line(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  return message;
}

}  // namespace

}  // namespace ilgap::python

PYBIND11_MODULE(_ilgap, m) {
  using namespace ilgap::python;
  m.doc() = "ilgap: exact checks of imitation-learning rates (BC, MM, RE) on tabular MDPs";
  m.attr("__version__") = ILGAP_VERSION;
  static py::exception<ilgap::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ilgap::SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  static py::exception<ilgap::IoError> io_error(m, "IoError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr failure) {
    try {
      if (failure) std::rethrow_exception(failure);
    } catch (const ilgap::InputError& e) {
      input_error(one_line(e.what()).c_str());
    } catch (const ilgap::SolverError& e) {
      solver_error(one_line(e.what()).c_str());
    } catch (const ilgap::IoError& e) {
      io_error(one_line(e.what()).c_str());
    }
  });
  bind_instances(m);
  bind_data(m);
  bind_solve(m);
  bind_sweep(m);
  bind_bounds(m);
}
