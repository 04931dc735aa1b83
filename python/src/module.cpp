// The _zoo extension module (python/README.md): zoo.Error, zoo.Config, and
// the classes of bind_data.cpp and bind_models.cpp. python/zoo/__init__.py
// imports torch first (the tensor types), then this.
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/runtime.h>
#include <zoo/version.h>

#include "cli.h"
#include "module.h"

namespace zoo::python {
namespace py = pybind11;
namespace {

// A TOML basic string.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\', out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<int>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A Python value as the text of a TOML value: what `--set KEY=TEXT` takes.
std::string toml_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    std::string text = py::repr(v).cast<std::string>();  // shortest round trip
    if (text.find_first_of(".eE") == std::string::npos) text += ".0";
    return text;
  }
  if (py::isinstance<py::str>(v)) return toml_string(v.cast<std::string>());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (const py::handle& item : v) {
      if (out.size() > 1) out += ", ";
      out += toml_value(item);
    }
    return out + "]";
  }
  throw py::type_error(
      fmt::format("zoo.Config: a value is a bool, int, float, str or a list "
                  "of them, got {}",
                  py::str(py::type::of(v).attr("__name__")).cast<std::string>()));
}

void bind_config(py::module_& m) {
  py::class_<Config>(m, "Config", R"(A zoo config (TOML with `extends` and profiles), resolved.

Config(path, profile=None, overrides=()) loads PATH, applies the profile, then
each override "KEY=VALUE" as `--set` does. `toml` is the resolved text;
zoo.Config.get (python/zoo/config.py) reads a value.)")
      .def(py::init([](const py::object& path, const std::string& profile,
                       const std::vector<std::string>& overrides) {
             Config c = Config::load(path_of(path));
             if (!profile.empty()) c.apply_profile(profile);
             for (const std::string& s : overrides)
               c.set_assignment(s);
             return c;
           }),
           py::arg("path"), py::arg("profile") = "",
           py::arg("overrides") = std::vector<std::string>{})
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source) {
            return Config::parse(text, source);
          },
          py::arg("text"), py::arg("source") = "<python>",
          "A config from TOML text (`source` names it in messages).")
      .def(
          "set",
          [](Config& c, const std::string& key, const py::object& value) {
            c.set_assignment(key + "=" + toml_value(value));
          },
          py::arg("key"), py::arg("value"), "Sets KEY as `--set KEY=VALUE` does.")
      .def("apply_profile", &Config::apply_profile, py::arg("name"))
      .def("table", &Config::table, py::arg("key"), "The table KEY as a Config of its own.")
      .def("has", &Config::has, py::arg("key"))
      .def("__contains__", &Config::has)
      .def("keys", &Config::keys)
      .def("hash", &Config::hash)
      .def_property_readonly("toml", &Config::to_toml, "The resolved config as TOML text.")
      .def("__repr__", [](const Config& c) {
        return fmt::format("<zoo.Config {}>", c.prefix().empty() ? "" : c.prefix());
      });
}

}  // namespace

Config copy_of(const Config& c) {
  // Copies of a Config share its state: a merge into an empty one is a
  // deep copy (values, each key's origin, which keys are paths).
  Config fresh;
  fresh.merge(c.prefix(), c);
  return c.prefix().empty() ? fresh : fresh.table(c.prefix());
}

Config config_of(const py::object& source) {
  if (py::isinstance<Config>(source)) return copy_of(source.cast<Config>());
  return Config::load(path_of(source));
}

std::string path_of(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

}  // namespace zoo::python

PYBIND11_MODULE(_zoo, m) {
  namespace py = pybind11;
  m.doc() = "zoo's C++ core: datasets, models and metrics (python/README.md)";
  m.attr("__version__") = ZOO_VERSION;
  // zoo's one-line messages, as zoo.Error (a RuntimeError); a usage error
  // of a shared CLI step is one too.
  static py::exception<zoo::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const zoo::Error& e) {
      error(e.what());
    } catch (const zoo::cli::UsageError& e) {
      error(e.what());
    }
  });
  m.def("keep_freed_memory", &zoo::keep_freed_memory,
        "Keeps freed memory in the heap (glibc): what the zoo command does at start-up; "
        "zoo's import calls it (python/README.md).");
  m.def("set_threads", &zoo::set_threads, py::arg("threads"),
        "LibTorch's, OpenMP's and the BLAS's threads, as zoo --threads (0: all cores); "
        "returns the count in effect.");
  zoo::python::bind_config(m);
  zoo::python::bind_data(m);
  zoo::python::bind_models(m);
}
