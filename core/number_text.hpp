// Internal: one text token as a number, the way every reader of outside text
// takes it (ground-truth CSVs, trajectory stamps, the CLI's value lists).
//
// std::from_chars, plus one optional leading '+' (which from_chars refuses),
// and the whole token consumed. "+-5" is not a number: from_chars would read
// the '-' after a stripped '+', and a TUM stamp "+-54713104646606586" once
// escaped an overflow check that way (fuzz_trajectory,
// fuzz/regressions/trajectory/). A floating-point value must be finite:
// "inf", "nan" and out-of-range values are refused.
#pragma once

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace bfar {

/// Parses all of `token` into `value`; false (value unspecified) if it is not
/// one number of type T.
template <class T>
[[nodiscard]] bool number_from_text(std::string_view token, T& value) noexcept {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (!token.empty() && token.front() == '-') return false;
  }
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if constexpr (std::is_floating_point_v<T>)
    if (ec == std::errc() && !std::isfinite(value)) return false;
  return ec == std::errc() && end == token.data() + token.size();
}

}  // namespace bfar
