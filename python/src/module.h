#pragma once
// What module.cpp offers the other files of the _zoo module, without
// torch's headers.
#include <pybind11/pybind11.h>

#include <zoo/config.h>

namespace zoo::python {

// A Config from a path (str or os.PathLike) or a copy of a zoo.Config (a
// model or dataset never shares the caller's config, nor its used marks).
Config config_of(const pybind11::object& source);
// A deep copy: Config's own copies share one state.
Config copy_of(const Config& c);
// A path argument (str or os.PathLike) as a string; TypeError otherwise.
std::string path_of(const pybind11::handle& path);

void bind_data(pybind11::module_& m);
void bind_models(pybind11::module_& m);

}  // namespace zoo::python
