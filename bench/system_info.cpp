#include "bfar/bench/system_info.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <utility>

namespace bfar::bench {
namespace {

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  const auto last = s.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

std::optional<std::string> read_line(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  return trim(line);
}

/// "48K", "2048K", "300M" -> bytes.
std::size_t parse_size(const std::string& text) {
  std::size_t value = 0, i = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9')
    value = value * 10 + static_cast<std::size_t>(text[i++] - '0');
  if (i < text.size()) {
    switch (text[i]) {
      case 'K':
        value <<= 10;
        break;
      case 'M':
        value <<= 20;
        break;
      case 'G':
        value <<= 30;
        break;
      default:
        break;
    }
  }
  return value;
}

}  // namespace

std::size_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib << 10;
  return 0;
}

std::size_t last_level_cache_bytes() {
  namespace fs = std::filesystem;
  std::size_t best = 0;
  int best_level = 0;
  std::error_code ec;
  const fs::path root("/sys/devices/system/cpu/cpu0/cache");
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("index", 0) != 0) continue;
    const auto type = read_line(entry.path() / "type");
    const auto level = read_line(entry.path() / "level");
    const auto size = read_line(entry.path() / "size");
    if (!type || !level || !size || *type == "Instruction") continue;
    const int l = std::atoi(level->c_str());
    const std::size_t bytes = parse_size(*size);
    if (l > best_level || (l == best_level && bytes > best)) {
      best_level = l;
      best = bytes;
    }
  }
  return best;
}

CpuInfo read_cpu_info() {
  CpuInfo info;
  std::ifstream in("/proc/cpuinfo");
  std::string line, physical;
  std::set<std::pair<std::string, std::string>> cores;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon)), value = trim(line.substr(colon + 1));
    if (key == "model name" && info.model.empty()) info.model = value;
    if (key == "physical id") physical = value;
    if (key == "core id") cores.insert({physical, value});
  }
  info.physical_cores = static_cast<int>(cores.size());
  return info;
}

}  // namespace bfar::bench
