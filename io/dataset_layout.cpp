#include "bfar/io/dataset_layout.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <limits>
#include <string>
#include <system_error>
#include <unordered_set>
#include <utility>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/reader_text.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

using detail::trim;
using detail::plural;
using detail::is_dir;

namespace fs = std::filesystem;

constexpr const char* kNotADataset =
    "not a dataset sequence folder: expected radar/ (Oxford, Boreas), sensor_data/radar/polar/ "
    "(MulRan) or Navtech_Polar/ (RADIATE)";

bool is_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::optional<std::int64_t> parse_int(std::string_view text) noexcept {
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

bool all_digits(std::string_view text) noexcept {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

// Calls f(line_number, line) for every line of a text file read at once.
template <class F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    f(++line_no, text.substr(pos, end - pos));
    pos = end + 1;
  }
}

std::string shown(std::string_view line) {
  constexpr std::size_t kMax = 60;
  std::string out(trim(line).substr(0, kMax));
  if (trim(line).size() > kMax) out += "...";
  return "'" + out + "'";
}

// --- the folder --------------------------------------------------------------

struct FileKey {
  std::int64_t key = 0;  ///< the number of the file name
  fs::path path;
};

// <digits>.png files of `dir`, sorted by number; `ignored` counts the rest.
std::vector<FileKey> list_numbered_pngs(const fs::path& dir, std::size_t& ignored) {
  std::vector<FileKey> files;
  ignored = 0;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  if (ec) throw IoError(dir.string(), "cannot list the folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw IoError(dir.string(), "cannot list the folder: " + ec.message());
    const fs::path& path = it->path();
    const std::string name = path.filename().string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0) {
      const std::string_view stem(name.data(), name.size() - 4);
      if (all_digits(stem))
        if (const auto key = parse_int(stem)) {
          files.push_back({*key, path});
          continue;
        }
    }
    if (!is_dir(path)) ++ignored;
  }
  std::sort(files.begin(), files.end(),
            [](const FileKey& a, const FileKey& b) { return a.key < b.key; });
  return files;
}

// --- index files ---------------------------------------------------------------

using IndexEntry = ScanIndexEntry;

[[noreturn]] void bad_line(const fs::path& file, std::size_t line_no, std::string_view line,
                           const char* expected) {
  throw IoError(file.string(), "line " + std::to_string(line_no) + ": expected " + expected +
                                   ", found " + shown(line));
}

// radar.timestamps: "<stamp> <flag>" (the flag is optional and not used).
std::vector<IndexEntry> read_stamp_index(std::string_view text, const fs::path& file,
                                         StampUnit unit, const char* expected) {
  std::vector<IndexEntry> entries;
  for_each_line(text, [&](std::size_t line_no, std::string_view line) {
    std::string_view content = line;
    if (const auto comma = content.find(','); comma != std::string_view::npos)
      content = content.substr(0, comma);  // MulRan stamp files may be CSV
    const auto tokens = split_whitespace(content);
    if (tokens.empty()) return;
    const auto stamp = parse_int(tokens[0]);
    if (!stamp || tokens.size() > 2 || (tokens.size() == 2 && !parse_int(tokens[1])))
      bad_line(file, line_no, line, expected);
    entries.push_back({*stamp, stamp_to_us(*stamp, unit), line_no});
  });
  return entries;
}

// Navtech_Polar.txt: "Frame: 000001 Time: 1574859771.744660".
std::vector<IndexEntry> read_radiate_index(std::string_view text, const fs::path& file) {
  std::vector<IndexEntry> entries;
  constexpr const char* kExpected = "'Frame: <n> Time: <seconds>'";
  for_each_line(text, [&](std::size_t line_no, std::string_view line) {
    const auto tokens = split_whitespace(line);
    if (tokens.empty()) return;
    if (tokens.size() != 4 || tokens[0] != "Frame:" || tokens[2] != "Time:" ||
        !all_digits(tokens[1]))
      bad_line(file, line_no, line, kExpected);
    const auto frame = parse_int(tokens[1]);
    const auto stamp = parse_seconds_to_us(tokens[3]);
    if (!frame || !stamp) bad_line(file, line_no, line, kExpected);
    entries.push_back({*frame, *stamp, line_no});
  });
  return entries;
}

// Joins an index with the folder: see the listing rules in the header.
// `file_label(key)` names the file an entry would have.
template <class Label>
ScanListing reconcile(const fs::path& index_file, std::vector<IndexEntry> entries,
                      const std::vector<FileKey>& files, const fs::path& scan_dir,
                      Label&& file_label) {
  ScanListing out;
  const std::string index_name = index_file.filename().string();
  const std::string dir_name = scan_dir.filename().string() + "/";

  std::size_t out_of_order = 0, first_out_of_order = 0;
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (entries[i].stamp_us < entries[i - 1].stamp_us && out_of_order++ == 0)
      first_out_of_order = i;
  if (out_of_order > 0)
    out.problems.push_back(
        index_name + ": non-monotonic stamps, " + plural(out_of_order, "stamp", "stamps") +
        " earlier than the line before (first at line " +
        std::to_string(entries[first_out_of_order].line) + ": " +
        std::to_string(entries[first_out_of_order].stamp_us) + " us after " +
        std::to_string(entries[first_out_of_order - 1].stamp_us) +
        " us); scans are used in time order");

  std::stable_sort(entries.begin(), entries.end(), [](const IndexEntry& a, const IndexEntry& b) {
    return a.stamp_us < b.stamp_us;
  });
  std::vector<IndexEntry> unique;
  std::unordered_set<std::int64_t> seen_keys;
  std::size_t duplicates = 0;
  const IndexEntry* first_duplicate = nullptr;
  for (const IndexEntry& e : entries) {
    if ((!unique.empty() && unique.back().stamp_us == e.stamp_us) || !seen_keys.insert(e.key).second) {
      if (duplicates++ == 0) first_duplicate = &e;
      continue;
    }
    unique.push_back(e);
  }
  if (duplicates > 0)
    out.problems.push_back(index_name + ": " + plural(duplicates, "duplicate entry", "duplicate entries") +
                           " (first at line " + std::to_string(first_duplicate->line) + ": " +
                           std::to_string(first_duplicate->stamp_us) + " us); kept once");

  std::vector<std::int64_t> listed_keys;
  listed_keys.reserve(unique.size());
  std::size_t missing = 0;
  const IndexEntry* first_missing = nullptr;
  for (const IndexEntry& e : unique) {
    listed_keys.push_back(e.key);
    const auto it = std::lower_bound(files.begin(), files.end(), e.key,
                                     [](const FileKey& f, std::int64_t k) { return f.key < k; });
    if (it == files.end() || it->key != e.key) {
      if (missing++ == 0) first_missing = &e;
      continue;
    }
    out.scans.push_back({e.stamp_us, it->path});
  }
  if (missing > 0)
    out.problems.push_back(index_name + " lists " + plural(missing, "scan", "scans") + " with no file in " +
                           dir_name + " (first at line " + std::to_string(first_missing->line) +
                           ": " + file_label(first_missing->key) + ")");

  std::sort(listed_keys.begin(), listed_keys.end());
  std::size_t unlisted = 0;
  const FileKey* first_unlisted = nullptr;
  for (const FileKey& f : files)
    if (!std::binary_search(listed_keys.begin(), listed_keys.end(), f.key) && unlisted++ == 0)
      first_unlisted = &f;
  if (unlisted > 0)
    out.problems.push_back(dir_name + " has " + plural(unlisted, "PNG", "PNGs") + " not listed in " +
                           index_name + " (first: " + first_unlisted->path.filename().string() +
                           "); not used");
  // Keys and stamps both sorted: a second stamp for the same time cannot remain.
  return out;
}

// A folder without index: the file names are the stamps.
ScanListing from_file_names(const std::vector<FileKey>& files, StampUnit unit) {
  ScanListing out;
  out.scans.reserve(files.size());
  for (const FileKey& f : files) {
    const std::int64_t us = stamp_to_us(f.key, unit);
    if (!out.scans.empty() && out.scans.back().stamp_us == us) {
      out.problems.push_back("two scans share the stamp " + std::to_string(us) + " us (" +
                             out.scans.back().path.filename().string() + ", " +
                             f.path.filename().string() + "); the second is not used");
      continue;
    }
    out.scans.push_back({us, f.path});
  }
  return out;
}

DatasetLayout layout_at(const fs::path& root, DatasetFormat format) {
  DatasetLayout layout;
  layout.format = format;
  layout.root = root;
  switch (format) {
    case DatasetFormat::oxford:
      layout.scan_dir = root / "radar";
      layout.index_file = root / "radar.timestamps";
      layout.ground_truth = root / "gt" / "radar_odometry.csv";
      layout.has_gps = is_dir(root / "gps");
      break;
    case DatasetFormat::boreas:
      layout.scan_dir = root / "radar";
      layout.ground_truth = root / "applanix" / "radar_poses.csv";
      break;
    case DatasetFormat::mulran:
      layout.scan_dir = root / "sensor_data" / "radar" / "polar";
      layout.index_file = root / "sensor_data" / "navtech_top_stamp.csv";
      layout.ground_truth = root / "global_pose.csv";
      break;
    case DatasetFormat::radiate:
      layout.scan_dir = root / "Navtech_Polar";
      layout.index_file = root / "Navtech_Polar.txt";
      break;
  }
  return layout;
}

std::optional<DatasetFormat> format_at(const fs::path& root) {
  if (is_dir(root / "sensor_data" / "radar" / "polar")) return DatasetFormat::mulran;
  if (is_dir(root / "Navtech_Polar")) return DatasetFormat::radiate;
  if (is_dir(root / "radar")) {
    if (is_dir(root / "applanix") || boreas_folder_time(root.filename().string()))
      return DatasetFormat::boreas;
    return DatasetFormat::oxford;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::int64_t> parse_seconds_to_us(std::string_view text) noexcept {
  const std::size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  std::string_view fraction = dot == std::string_view::npos ? std::string_view() : text.substr(dot + 1);
  if (!all_digits(whole) || (dot != std::string_view::npos && !all_digits(fraction)) ||
      whole.size() > 12)
    return std::nullopt;
  const auto seconds = parse_int(whole);
  if (!seconds) return std::nullopt;
  std::int64_t micro = 0;
  for (std::size_t i = 0; i < 6; ++i)
    micro = micro * 10 + (i < fraction.size() ? fraction[i] - '0' : 0);
  return *seconds * 1000000 + micro;
}

std::optional<std::int64_t> boreas_folder_time(std::string_view name) noexcept {
  // boreas-YYYY-MM-DD-HH-MM
  constexpr std::string_view kPrefix = "boreas-";
  if (name.size() != kPrefix.size() + 16 || name.substr(0, kPrefix.size()) != kPrefix)
    return std::nullopt;
  const std::string_view date = name.substr(kPrefix.size());
  int parts[5] = {};
  const std::size_t starts[5] = {0, 5, 8, 11, 14}, lengths[5] = {4, 2, 2, 2, 2};
  for (int i = 0; i < 5; ++i) {
    const std::string_view field = date.substr(starts[i], lengths[i]);
    if (!all_digits(field) || (i > 0 && date[starts[i] - 1] != '-')) return std::nullopt;
    parts[i] = static_cast<int>(*parse_int(field));
  }
  using namespace std::chrono;
  const year_month_day ymd{year{parts[0]}, month{static_cast<unsigned>(parts[1])},
                           day{static_cast<unsigned>(parts[2])}};
  if (!ymd.ok() || parts[3] > 23 || parts[4] > 59) return std::nullopt;
  const auto days = sys_days{ymd}.time_since_epoch().count();
  return std::int64_t{days} * 86400 + parts[3] * 3600 + parts[4] * 60;
}

DatasetLayout detect_layout(const fs::path& input, std::optional<DatasetFormat> format) {
  fs::path path = input.lexically_normal();
  if (!path.has_filename() && path.has_parent_path()) path = path.parent_path();  // "dir/"
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw IoError(input.string(), "does not exist");
  if (status.type() != fs::file_type::directory)
    throw IoError(input.string(), "is not a folder (expected a dataset sequence folder)");

  // A scan folder was given: climb to the sequence root.
  fs::path root = path;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  const std::string name = absolute.filename().string();
  const fs::path parent = absolute.parent_path();
  if (name == "polar" && parent.filename() == "radar" &&
      parent.parent_path().filename() == "sensor_data")
    root = parent.parent_path().parent_path();
  else if (name == "Navtech_Polar" || (name == "radar" && !is_dir(absolute / "radar")))
    root = parent;

  const std::optional<DatasetFormat> found = format_at(root);
  if (!format) {
    if (!found) throw IoError(input.string(), kNotADataset);
    return layout_at(root, *found);
  }
  DatasetLayout layout = layout_at(root, *format);
  if (!is_dir(layout.scan_dir))
    throw IoError(input.string(), std::string("is not a ") + to_string(*format) +
                                      " sequence: it has no " +
                                      layout.scan_dir.lexically_relative(root).string() + "/ folder");
  return layout;
}

std::vector<ScanIndexEntry> parse_stamp_index(std::string_view text, const fs::path& file,
                                              DatasetFormat format, StampUnit unit) {
  return read_stamp_index(text, file, unit,
                          format == DatasetFormat::mulran ? "'<timestamp in ns>'"
                                                          : "'<timestamp> <flag>'");
}

std::vector<ScanIndexEntry> parse_radiate_index(std::string_view text, const fs::path& file) {
  return read_radiate_index(text, file);
}

ScanListing list_scans(const DatasetLayout& layout, StampUnit unit) {
  std::size_t ignored = 0;
  const std::vector<FileKey> files = list_numbered_pngs(layout.scan_dir, ignored);
  ScanListing listing;
  switch (layout.format) {
    case DatasetFormat::oxford:
    case DatasetFormat::mulran: {
      if (is_file(layout.index_file)) {
        listing = reconcile(layout.index_file,
                            parse_stamp_index(read_file_text(layout.index_file), layout.index_file,
                                              layout.format, unit),
                            files, layout.scan_dir,
                            [](std::int64_t key) { return std::to_string(key) + ".png"; });
      } else {
        listing = from_file_names(files, unit);
        if (layout.format == DatasetFormat::oxford)
          listing.problems.insert(listing.problems.begin(),
                                  "radar.timestamps is missing: scans are taken from radar/*.png");
      }
      break;
    }
    case DatasetFormat::boreas:
      listing = from_file_names(files, unit);
      break;
    case DatasetFormat::radiate: {
      if (!is_file(layout.index_file))
        throw IoError(layout.index_file.string(),
                      "file does not exist: RADIATE frame times are needed (the "
                      "Navtech_Polar/<n>.png names are frame numbers, not times)");
      listing = reconcile(layout.index_file,
                          read_radiate_index(read_file_text(layout.index_file), layout.index_file), files,
                          layout.scan_dir, [&](std::int64_t key) {
                            std::string n = std::to_string(key);
                            return std::string(n.size() < 6 ? 6 - n.size() : 0, '0') + n + ".png";
                          });
      break;
    }
  }
  if (ignored > 0)
    listing.problems.push_back(layout.scan_dir.filename().string() + "/ has " +
                               plural(ignored, "file", "files") +
                               " whose name is not <number>.png; ignored");
  return listing;
}

}  // namespace bfar::io
