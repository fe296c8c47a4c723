#include "python/errors.h"

#include "cli/commands.h"
#include "io/common/parse_error.h"
#include "mapping/pipeline/vsdm_pipeline.h"

namespace py = pybind11;

namespace vsdm::python {
namespace {

// The exception classes, created once at import and never freed (as
// pybind11's own register_exception does): the translator is a plain
// function and finds them here.
PyObject* g_error = nullptr;
PyObject* g_file_error = nullptr;
PyObject* g_input_error = nullptr;

PyObject* new_class(const char* name, const char* doc, PyObject* bases) {
  PyObject* cls = PyErr_NewExceptionWithDoc(name, doc, bases, nullptr);
  if (!cls) throw py::error_already_set();
  return cls;
}

void raise_file_error(const std::string& message, const std::string& path, std::size_t line) {
  py::object e = py::reinterpret_borrow<py::object>(g_file_error)(message);
  e.attr("path") = path;
  e.attr("line") = line;
  PyErr_SetObject(g_file_error, e.ptr());
}

}  // namespace

void register_errors(py::module_& m) {
  g_error = new_class("vsdm.Error", "Every error of the vsdm module.", PyExc_Exception);
  {
    py::tuple bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_OSError));
    g_file_error = new_class("vsdm.FileError",
                             "A file that cannot be read or written: the message is the tool's "
                             "(file:line: expected X, found Y); .path and .line (0: the file as a whole).",
                             bases.ptr());
  }
  {
    py::tuple bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
    g_input_error = new_class("vsdm.InputError",
                              "Input vsdm cannot use: arrays of the wrong shape or type, an invalid or "
                              "unmappable mesh, a bad option or target. The message is the tool's.",
                              bases.ptr());
  }
  m.attr("Error") = py::handle(g_error);
  m.attr("FileError") = py::handle(g_file_error);
  m.attr("InputError") = py::handle(g_input_error);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileFailure& e) {
      raise_file_error(e.what(), e.path(), e.line());
    } catch (const ParseError& e) {
      raise_file_error(e.what(), e.file(), e.line());
    } catch (const InputFailure& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const VsdmInputError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const cli::UsageError& e) {
      PyErr_SetString(g_input_error, e.message.c_str());
    }
  });
}

}  // namespace vsdm::python
