// nefsim's errors as Python exceptions with the command line's messages: nefsim.Error and its
// subclasses, a ValidationError carrying the object and field it names (also a ValueError, as
// Python's own checks raise) and a ModelFileError its file, line and column.

#include "nefsim/core/errors.hpp"

#include "bindings.hpp"

namespace nefsim::python {

void bind_errors(py::module_& m) {
  // Held for the module's lifetime (the translator below raises them).
  static py::handle error, validation, model_file, build, simulation;
  error = py::exception<Error>(m, "Error").release();
  validation = py::exception<ValidationError>(
                   m, "ValidationError", py::make_tuple(error, py::handle(PyExc_ValueError)).ptr())
                   .release();
  model_file = py::exception<ModelFileError>(m, "ModelFileError", error.ptr()).release();
  build = py::exception<BuildError>(m, "BuildError", error.ptr()).release();
  simulation = py::exception<SimulationError>(m, "SimulationError", error.ptr()).release();

  // The most derived first; an InternalError (a bug in nefsim) stays pybind11's RuntimeError.
  // By value: pybind11 takes a function of this signature.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr p) {
    const auto raise = [](py::handle type, const std::exception& e, const py::dict& attrs) {
      const py::object value = type(e.what());
      for (const auto& [key, item] : attrs) py::setattr(value, key, item);
      PyErr_SetObject(type.ptr(), value.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ValidationError& e) {
      py::dict attrs;
      attrs["object"] = e.object();
      attrs["attr"] = e.attr();
      attrs["message"] = e.message();
      raise(validation, e, attrs);
    } catch (const ModelFileError& e) {
      py::dict attrs;
      attrs["file"] = e.file();
      attrs["line"] = e.line();
      attrs["col"] = e.col();
      attrs["path"] = e.path();
      raise(model_file, e, attrs);
    } catch (const BuildError& e) {
      raise(build, e, {});
    } catch (const SimulationError& e) {
      raise(simulation, e, {});
    } catch (const Error& e) {
      raise(error, e, {});
    }
  });
}

}  // namespace nefsim::python
