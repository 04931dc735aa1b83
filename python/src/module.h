#pragma once
// What module.cpp offers the other files of the _zoo module, without
// torch's headers.
#include <pybind11/pybind11.h>

#include <zoo/config.h>

namespace zoo::python {

// A Config from a path (str or os.PathLike) or a zoo.Config.
Config config_of(const pybind11::object& source);

void bind_data(pybind11::module_& m);
void bind_models(pybind11::module_& m);

}  // namespace zoo::python
