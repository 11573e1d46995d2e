// BFAR_VECTOR_LOOPS: for a function whose work is a few long loops over row
// buffers (the simulator's speckle filter), so that those loops vectorise in
// the sanitizer lane too (docs/architecture.md, "Sanitizers and fuzzing").
//
// UndefinedBehaviorSanitizer's per-access checks (null, alignment,
// object-size, pointer-overflow) each put a branch and a handler call on
// every load and store, which clang cannot vectorise: the speckle filter ran
// scalar there and took 80 % of the simulator suites' time. This turns only
// those four off in the marked function. AddressSanitizer still checks every
// access (out of bounds, use after free), and the other UBSan checks stay.
// Without sanitizers it does nothing.
#pragma once

#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 8)
#define BFAR_VECTOR_LOOPS \
  __attribute__((no_sanitize("null", "alignment", "object-size", "pointer-overflow")))
#else
#define BFAR_VECTOR_LOOPS
#endif
