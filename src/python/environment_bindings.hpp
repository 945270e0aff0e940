#pragma once
// opapack.Env (the Gymnasium API over learning::Environment) and opapack.Planner.

#include <pybind11/pybind11.h>

namespace opapack::python {

void bind_environment(pybind11::module_& m);

}  // namespace opapack::python
