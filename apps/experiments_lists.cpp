#include "bfar/apps/experiments_lists.hpp"

#include "bfar/core/error.hpp"
#include "bfar/core/number_text.hpp"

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
    if (!number_from_text(item, v))
      throw ConfigError(option, std::string(text),
                        "'" + std::string(item) + "' is not a finite number");
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return values;
}

}  // namespace bfar::cli
