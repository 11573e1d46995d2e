// Errors in the words of the command line. The libraries name the field of a
// config that was wrong ("pfa_ub = 2: ..."); a user typed an option, so the
// commands rethrow a ConfigError with the option instead ("--pfa-ub = 2: ...").
// Value and reason are kept, and so is every other error.
//
//   with_option("--threads", [&] { resolve_thread_count(threads); });
//   const auto c = with_options(option_for_field, [&] { return make_config(); });
#pragma once

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "bfar/core/error.hpp"
#include "bfar/core/threads.hpp"

namespace bfar::cli {

/// Returns what `body` returns; a ConfigError from it is rethrown with `option`
/// as its field.
template <class Body>
decltype(auto) with_option(const std::string& option, Body&& body) {
  try {
    return std::forward<Body>(body)();
  } catch (const ConfigError& e) {
    throw ConfigError(option, e.value(), e.reason());
  }
}

/// Returns what `body` returns; a ConfigError from it is rethrown with
/// `option_of(field)` as its field, or as it is where that is "".
template <class OptionOf, class Body>
decltype(auto) with_options(const OptionOf& option_of, Body&& body) {
  try {
    return std::forward<Body>(body)();
  } catch (const ConfigError& e) {
    const std::string option = option_of(e.field());
    if (option.empty()) throw;
    throw ConfigError(option, e.value(), e.reason());
  }
}

/// A field-to-option table for with_options: the listed fields get their
/// option, any other field "" (the error is kept as it is).
class FieldOptions {
 public:
  FieldOptions(std::initializer_list<std::pair<const char*, const char*>> options)
      : options_(options) {}
  std::string operator()(const std::string& field) const {
    for (const auto& [f, option] : options_)
      if (field == f) return option;
    return "";
  }

 private:
  std::vector<std::pair<const char*, const char*>> options_;
};

/// Checks --threads alone (a negative or too large count) before any work,
/// without reading BFAR_THREADS (0 means "BFAR_THREADS or all cores", which
/// is resolved, and named as itself, where the workers start).
inline void check_threads_option(int threads) {
  if (threads != 0) with_option("--threads", [&] { resolve_thread_count(threads); });
}

}  // namespace bfar::cli
