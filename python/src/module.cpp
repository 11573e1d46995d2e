// The extension module bfar._bfar; python/bfar/__init__.py re-exports it.
#include "bindings.hpp"

NB_MODULE(_bfar, m) {
  using namespace bfar::python;
  m.doc() = "bfar: bounded false-alarm-rate radar detection and odometry (C++ core)";
  // Errors first: every other binding may raise them.
  bind_errors(m);
  bind_threshold_math(m);
  bind_detector(m);
  bind_io(m);
  bind_odometry(m);
  bind_simulator(m);
  bind_evaluation(m);
}
