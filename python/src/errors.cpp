// bfar's C++ exceptions as Python exceptions (core/error.hpp):
//   bfar.Error            base of all, an Exception
//   bfar.ConfigError      (Error, ValueError)  .field .value .reason
//   bfar.InputError       (Error, ValueError)
//   bfar.IoError          (Error, OSError)     .filename .problem
//   bfar.FileNotFound     (IoError, FileNotFoundError) when the path does not exist
//   bfar.BackendError     (Error, RuntimeError)
// The message is the C++ what() unchanged ("train = 0: must be >= 1").
#include <Python.h>

#include <filesystem>
#include <system_error>

#include <nanobind/eval.h>

#include "bfar/core/error.hpp"
#include "bindings.hpp"

namespace bfar::python {
namespace {

// Module-lifetime type objects (owned by the module's attributes).
PyObject* g_error = nullptr;
PyObject* g_config = nullptr;
PyObject* g_input = nullptr;
PyObject* g_io = nullptr;
PyObject* g_not_found = nullptr;
PyObject* g_backend = nullptr;

PyObject* new_type(nb::module_& m, const char* name, const char* doc, nb::handle bases,
                   nb::handle body = nb::handle()) {
  const std::string qualified = std::string("bfar.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), body.ptr());
  if (type == nullptr) throw nb::python_error();
  m.attr(name) = nb::handle(type);
  return type;
}

// Raises `type(message)` with extra attributes set on the instance.
void raise(PyObject* type, const char* message,
           std::initializer_list<std::pair<const char*, const std::string*>> attributes = {}) {
  nb::object instance = nb::steal(PyObject_CallFunction(type, "s", message));
  if (!instance.is_valid()) return;  // the constructor's own error stays set
  for (const auto& [name, value] : attributes) instance.attr(name) = nb::str(value->c_str());
  PyErr_SetObject(type, instance.ptr());
}

bool path_missing(const std::string& path) {
  std::error_code ec;
  return !path.empty() && !std::filesystem::exists(path, ec) && !ec;
}

}  // namespace

void bind_errors(nb::module_& m) {
  g_error = new_type(m, "Error", "Base of every exception bfar raises.",
                     nb::handle(PyExc_Exception));
  const auto pair = [](PyObject* a, PyObject* b) {
    return nb::make_tuple(nb::handle(a), nb::handle(b));
  };
  g_config = new_type(m, "ConfigError",
                      "An invalid setting; .field, .value and .reason say which and why.",
                      pair(g_error, PyExc_ValueError));
  g_input = new_type(m, "InputError", "Input data that cannot be processed.",
                     pair(g_error, PyExc_ValueError));
  // OSError's own __str__ turns an instance with .filename set into
  // "[Errno None] None: 'path'", dropping the message: keep the C++ what().
  nb::dict io_body, builtins;
  builtins["__builtins__"] = nb::handle(PyEval_GetBuiltins());
  nb::exec("def __str__(self):\n    return str(self.args[0]) if self.args else ''\n", builtins,
           io_body);
  g_io = new_type(m, "IoError",
                  "A file that cannot be read or written; .filename names it, .problem says why.",
                  pair(g_error, PyExc_OSError), io_body);
  g_not_found = new_type(m, "FileNotFound", "An IoError for a path that does not exist.",
                         pair(g_io, PyExc_FileNotFoundError));
  g_backend = new_type(m, "BackendError",
                       "A backend that is unknown, not compiled in, or not supported here.",
                       pair(g_error, PyExc_RuntimeError));

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      raise(g_config, e.what(), {{"field", &e.field()}, {"value", &e.value()}, {"reason", &e.reason()}});
    } catch (const InputError& e) {
      raise(g_input, e.what());
    } catch (const IoError& e) {
      raise(path_missing(e.path()) ? g_not_found : g_io, e.what(),
            {{"filename", &e.path()}, {"problem", &e.problem()}});
    } catch (const BackendError& e) {
      raise(g_backend, e.what());
    } catch (const Error& e) {
      raise(g_error, e.what());
    }
  });
}

}  // namespace bfar::python
