// C++ exceptions as Python exceptions, each with the C++ message unchanged:
//   std::invalid_argument          -> ValueError (pybind11's own translation)
//   io::FileAccessError            -> FileNotFoundError / IsADirectoryError / PermissionError /
//                                     OSError by its errno, with .errno and .file set (not
//                                     .filename, with which str() would no longer be the
//                                     C++ message)
//   io::FormatError                -> ofnav.FormatError (a ValueError) with .file, .location
//                                     and .line (None when the error has no line)
//   MapGenerationFailed            -> ofnav.MapGenerationFailed (a RuntimeError)
//   Cancelled                      -> KeyboardInterrupt
//   std::filesystem::filesystem_error -> OSError
//   other std::runtime_error       -> RuntimeError (pybind11's)
#include <cerrno>
#include <filesystem>
#include <regex>

#include "bindings.hpp"
#include "ofnav/common/cancellation.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/map/map_generators.hpp"

namespace ofnav::python {

namespace {

PyObject* osErrorType(int error) {
  switch (error) {
    case ENOENT:
      return PyExc_FileNotFoundError;
    case EISDIR:
      return PyExc_IsADirectoryError;
    case EACCES:
    case EPERM:
      return PyExc_PermissionError;
    default:
      return PyExc_OSError;
  }
}

void raise(PyObject* type, const std::string& message, const py::dict& attributes) {
  py::object error = py::reinterpret_borrow<py::object>(type)(message);
  for (auto item : attributes) py::setattr(error, item.first, item.second);
  PyErr_SetObject(type, error.ptr());
}

}  // namespace

void bindErrors(py::module_& m) {
  static py::exception<io::FormatError> format_error(m, "FormatError", PyExc_ValueError);
  format_error.doc() =
      "A file ofnav reads is malformed. str(e) names the file, the place in it and the value; "
      "e.file is the file, e.location the place ('line 3', \"field 'resolution'\", or ''), "
      "e.line the line number when the place is a line, else None.";
  static py::exception<MapGenerationFailed> generation_failed(m, "MapGenerationFailed",
                                                              PyExc_RuntimeError);
  generation_failed.doc() =
      "A map generator could not meet its guarantee (barn: no field with a path within "
      "max_attempts draws).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::FileAccessError& e) {
      py::dict a;
      a["file"] = py::str(e.file().string());
      a["errno"] = py::int_(e.errorNumber());
      raise(osErrorType(e.errorNumber()), e.what(), a);
    } catch (const io::FormatError& e) {
      py::dict a;
      a["file"] = py::str(e.file().string());
      a["location"] = py::str(e.location());
      std::smatch match;
      static const std::regex line(R"(^line (\d+))");
      a["line"] = std::regex_search(e.location(), match, line)
                      ? py::object(py::int_(std::stoll(match[1].str())))
                      : py::object(py::none());
      raise(format_error.ptr(), e.what(), a);
    } catch (const MapGenerationFailed& e) {
      PyErr_SetString(generation_failed.ptr(), e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      py::dict a;
      a["file"] = py::str(e.path1().string());
      a["errno"] = py::int_(e.code().value());
      raise(osErrorType(e.code().value()), e.what(), a);
    }
  });
}

}  // namespace ofnav::python
