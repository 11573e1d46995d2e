#include "bfar/apps/experiments_lists.hpp"

#include <charconv>
#include <cmath>

#include "bfar/core/error.hpp"

namespace bfar::cli {

std::vector<double> parse_number_list(std::string_view text, const std::string& option) {
  std::vector<double> values;
  const auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  if (trim(text).empty()) return values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        trim(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (item.empty())
      throw ConfigError(option, std::string(text), "has an empty item (values are comma-separated)");
    double v = 0.0;
    const char* first = item.data();
    if (*first == '+') ++first;  // from_chars takes no leading '+'
    if (first != item.data() && first != item.data() + item.size() && *first == '-')
      first = item.data();  // "+-5": not a number, rather than -5
    const auto r = std::from_chars(first, item.data() + item.size(), v);
    if (r.ec != std::errc() || r.ptr != item.data() + item.size() || !std::isfinite(v))
      throw ConfigError(option, std::string(text),
                        "'" + std::string(item) + "' is not a finite number");
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return values;
}

}  // namespace bfar::cli
