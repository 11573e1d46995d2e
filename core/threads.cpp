#include "bfar/core/threads.hpp"

#include <oneapi/tbb/info.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>

#include "bfar/core/error.hpp"

namespace bfar {
namespace {

int parse_thread_variable(const char* text) {
  const std::string_view s(text);
  int value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || value < 1 || value > kMaxThreads)
    throw ConfigError("BFAR_THREADS", std::string(s),
                      "must be a positive integer, at most " + std::to_string(kMaxThreads));
  return value;
}

}  // namespace

int resolve_thread_count(int requested) {
  if (requested < 0 || requested > kMaxThreads)
    throw ConfigError(
        "threads", std::to_string(requested),
        "must be between 0 (BFAR_THREADS or all cores) and " + std::to_string(kMaxThreads));
  if (requested > 0) return requested;
  const char* variable = std::getenv("BFAR_THREADS");
  if (variable != nullptr && *variable != '\0') return parse_thread_variable(variable);
  return std::clamp(tbb::info::default_concurrency(), 1, kMaxThreads);
}

}  // namespace bfar
