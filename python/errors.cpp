#include "errors.hpp"

#include "core/input_error.hpp"
#include "storage/database.hpp"

namespace py = pybind11;

namespace deburr::python {

namespace {

// The exception classes, made once at import and kept for the process's
// life (the module holds a reference too).
PyObject* input_error = nullptr;
PyObject* storage_error = nullptr;

PyObject* new_exception(py::module_& module, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("deburr.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (type == nullptr) throw py::error_already_set();
  module.add_object(name, py::reinterpret_borrow<py::object>(type));
  return type;
}

}  // namespace

void register_errors(py::module_& module) {
  PyObject* error = new_exception(module, "Error", PyExc_Exception, "Any error deburr reports.");
  const py::tuple input_bases = py::make_tuple(py::handle(error), py::handle(PyExc_ValueError));
  input_error = new_exception(module, "InputError", input_bases.ptr(),
                              "Bad input: an argument, a setting, a case, a file or a run. The "
                              "message is the line the CLI prints after 'deburr: error: '.");
  const py::tuple storage_bases = py::make_tuple(py::handle(error), py::handle(PyExc_RuntimeError));
  storage_error = new_exception(module, "StorageError", storage_bases.ptr(),
                                "A results file that cannot be read: missing, not a deburr "
                                "results file, damaged or of a newer schema.");
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const StorageError& e) {
      PyErr_SetString(storage_error, e.what());
    } catch (const InputError& e) {
      PyErr_SetString(input_error, e.what());
    }
  });
}

}  // namespace deburr::python
