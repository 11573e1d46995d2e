// The run-time backend registry (simdjson-style): an ordered list, best
// first; the active backend is resolved on first use, from BFAR_BACKEND when
// it is set, else the best supported one. Thread-safe.
#pragma once

#include <span>
#include <string_view>

#include "bfar/core/backend.hpp"

namespace bfar {

/// Every backend compiled into this build, best first.
std::span<const Backend* const> compiled_backends();

/// The backend named `name`; throws BackendError if it is unknown or not
/// supported on this machine, listing what exists.
const Backend& find_backend(std::string_view name);

/// What active_backend() resolves to for a BFAR_BACKEND value: `forced`
/// empty means the first supported backend; otherwise find_backend(forced),
/// with the error prefixed by "BFAR_BACKEND: ".
const Backend& select_backend(std::string_view forced);

/// The backend used when none is named: BFAR_BACKEND if set (a BackendError
/// if that name is unknown or unsupported — never a silent fallback), else
/// the first supported backend. Resolved once.
const Backend& active_backend();

/// The scalar reference backend: the test oracle, always available.
const Backend& scalar_backend();

}  // namespace bfar
