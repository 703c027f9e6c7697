// The library's exceptions as Python's: hummingbird.Error, and under it InputError (a ValueError with
// .file, .key, .line, .column, .expected), PluginLoadError and OutputError (an OSError), so a
// caller's `except hummingbird.InputError as e` reads what the command line prints before exit 2.
#include "bindings.h"

namespace hummingbird::python {
namespace {

// The exception types, made once at import (a translator is a plain function).
PyObject* input = nullptr;
PyObject* plugin = nullptr;
PyObject* output = nullptr;

PyObject* new_error(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("hummingbird.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

// An instance of type with the message, and the attributes given.
void raise(PyObject* type, const std::string& message, const py::dict& attributes = py::dict()) {
  py::object e = py::reinterpret_borrow<py::object>(type)(message);
  for (auto item : attributes) py::setattr(e, item.first, item.second);
  PyErr_SetObject(type, e.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
  PyObject* error = new_error(m, "Error", PyExc_Exception, "Any error of Hummingbird's.");
  input = new_error(m, "InputError", py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)).release().ptr(),
                              "Bad input: a scene, sweep or key that is refused. Attributes: file, key, line, "
                              "column (1-based; 0 unknown) and expected (what was expected, without the file).");
  plugin = new_error(m, "PluginLoadError", error,
                               "A controller plugin that cannot be found, loaded or is of another ABI; or "
                               "whose create() refused its config.");
  output = new_error(m, "OutputError", py::make_tuple(py::handle(error), py::handle(PyExc_OSError)).release().ptr(),
                               "A folder or file that cannot be written.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::dict a;
      a["file"] = e.file();
      a["key"] = e.key();
      a["line"] = e.line();
      a["column"] = e.column();
      a["expected"] = e.expected();
      raise(input, e.what(), a);
    } catch (const ConfigRejected& e) {
      raise(plugin, e.what());
    } catch (const PluginLoadError& e) {
      raise(plugin, e.what());
    } catch (const OutputError& e) {
      raise(output, e.what());
    } catch (const SweepInputError& e) {
      raise(input, e.what());
    }
  });
}

}  // namespace hummingbird::python
