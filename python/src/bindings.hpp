// What the binding files share: one bind_* function per concept (module.cpp
// calls them in order) and the names of the Python-side types.
#pragma once

#include <nanobind/nanobind.h>

namespace bfar::python {

namespace nb = nanobind;

void bind_errors(nb::module_& m);
void bind_detector(nb::module_& m);
void bind_threshold_math(nb::module_& m);
void bind_io(nb::module_& m);
void bind_odometry(nb::module_& m);
void bind_simulator(nb::module_& m);
void bind_evaluation(nb::module_& m);

/// types.SimpleNamespace(**fields): the plain records returned to Python
/// (odometry steps, run summaries), attribute access without a class each.
nb::object record(const nb::dict& fields);

}  // namespace bfar::python
