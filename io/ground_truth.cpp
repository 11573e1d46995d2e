#include "bfar/io/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/dataset_preset.hpp"
#include "bfar/io/rigid3.hpp"
#include "bfar/io/reader_text.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/number_text.hpp"

namespace bfar::io {
namespace {

using detail::trim;
using detail::plural;

namespace fs = std::filesystem;

// A row of a rotation matrix may be off by float rounding in a CSV; anything
// worse is not a rotation.
constexpr double kMaxOrthonormalityError = 1e-3;

void split_commas(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    fields.push_back(trim(line.substr(pos, comma == std::string_view::npos ? comma : comma - pos)));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
}

// Reads a CSV once and hands each non-empty line's fields to `f`.
class CsvReader {
 public:
  CsvReader(std::string_view text, const fs::path& path) : path_(path), text_(text) {}

  template <class F>
  void for_each(F&& f) {
    const std::string_view text = text_;
    std::size_t pos = 0, line_no = 0;
    std::vector<std::string_view> fields;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      const std::string_view line = trim(text.substr(pos, end - pos));
      ++line_no;
      pos = end + 1;
      if (line.empty()) continue;
      split_commas(line, fields);
      f(line_no, fields);
    }
  }

  [[noreturn]] void fail(std::size_t line_no, const std::string& problem) const {
    throw IoError(path_.string(), "line " + std::to_string(line_no) + ": " + problem);
  }

  const fs::path& path() const noexcept { return path_; }

 private:
  fs::path path_;
  std::string_view text_;
};

std::optional<std::size_t> index_of(std::span<const std::int64_t> stamps, std::int64_t stamp) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), stamp);
  if (it == stamps.end() || *it != stamp) return std::nullopt;
  return static_cast<std::size_t>(it - stamps.begin());
}

std::vector<std::size_t> column_indices(const CsvReader& csv, std::size_t line_no,
                                        const std::vector<std::string_view>& header,
                                        std::initializer_list<const char*> names,
                                        const char* expected) {
  std::vector<std::size_t> out;
  for (const char* name : names) {
    const auto it = std::find(header.begin(), header.end(), std::string_view(name));
    if (it == header.end())
      csv.fail(line_no, std::string("header has no column '") + name + "' (expected " + expected + ")");
    out.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  return out;
}

void require_fields(const CsvReader& csv, std::size_t line_no,
                    const std::vector<std::string_view>& fields, std::size_t needed) {
  if (fields.size() < needed)
    csv.fail(line_no, "has " + std::to_string(fields.size()) + " fields, expected at least " +
                          std::to_string(needed));
}

template <class T>
T field(const CsvReader& csv, std::size_t line_no, const std::vector<std::string_view>& fields,
        std::size_t column, const char* what) {
  T value{};
  if (!number_from_text(fields[column], value))
    csv.fail(line_no, std::string(what) + " '" + std::string(fields[column].substr(0, 40)) +
                          "' is not a " + (std::is_integral_v<T> ? "whole number" : "finite number"));
  return value;
}

// Scans without a pair, summarised.
void report_missing_pairs(const GroundTruth& gt, std::span<const std::int64_t> stamps,
                          std::vector<std::string>& problems) {
  if (stamps.size() < 2 || gt.pairs_matched == 0) return;
  std::size_t missing = 0, first = 0;
  for (std::size_t i = 1; i < stamps.size(); ++i)
    if (!gt.relative[i] && missing++ == 0) first = i;
  if (missing > 0)
    problems.push_back(plural(missing, "consecutive scan pair has", "consecutive scan pairs have") +
                       " no ground truth (first: scans " + std::to_string(first - 1) + " -> " +
                       std::to_string(first) + ", stamps " + std::to_string(stamps[first - 1]) +
                       " -> " + std::to_string(stamps[first]) + " us)");
}

void report_nothing_matched(const GroundTruth& gt, const fs::path& csv,
                            std::vector<std::string>& problems) {
  if (gt.rows == 0)
    problems.push_back(csv.filename().string() + " has no data rows");
  else if (gt.pairs_matched == 0)
    problems.push_back(csv.filename().string() + ": ground truth matches no scan pair (" +
                       plural(gt.rows, "row", "rows") + " read)");
}

// Relative and absolute poses from absolute 3-D poses per scan (see header).
void finish_from_absolute(const std::vector<std::optional<Rigid3>>& poses, GroundTruth& gt) {
  const std::size_t n = poses.size();
  gt.relative.assign(n, std::nullopt);
  gt.absolute.assign(n, std::nullopt);
  const auto ref = std::find_if(poses.begin(), poses.end(), [](const auto& p) { return p.has_value(); });
  if (ref == poses.end()) return;
  const Rigid3 ref_inverse = (*ref)->inverse();
  for (std::size_t i = 0; i < n; ++i) {
    if (!poses[i]) continue;
    gt.absolute[i] = project_to_se2(ref_inverse * *poses[i]);
    if (i > 0 && poses[i - 1]) {
      gt.relative[i] = project_to_se2(poses[i - 1]->inverse() * *poses[i]);
      ++gt.pairs_matched;
    }
  }
}

void report_scans_without_pose(const std::vector<std::optional<Rigid3>>& poses,
                               std::span<const std::int64_t> stamps, const char* why,
                               std::vector<std::string>& problems) {
  std::size_t missing = 0, first = 0;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!poses[i] && missing++ == 0) first = i;
  if (missing > 0 && missing < poses.size())
    problems.push_back(plural(missing, "scan has", "scans have") + " no ground-truth pose" + why +
                       " (first: scan " + std::to_string(first) + " at " +
                       std::to_string(stamps[first]) + " us)");
}

void check_tolerance(std::int64_t tolerance_us) {
  if (tolerance_us < 0)
    throw ConfigError("gt_tolerance_us", std::to_string(tolerance_us), "must not be negative");
}

}  // namespace

GroundTruth read_oxford_odometry(const fs::path& path, std::span<const std::int64_t> stamps) {
  return parse_oxford_odometry(read_file_text(path), path, stamps);
}

GroundTruth parse_oxford_odometry(std::string_view text, const fs::path& path,
                                  std::span<const std::int64_t> stamps) {
  constexpr const char* kExpected =
      "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
      "destination_radar_timestamp";
  CsvReader csv(text, path);
  GroundTruth gt;
  const std::size_t n = stamps.size();
  gt.relative.assign(n, std::nullopt);
  gt.absolute.assign(n, std::nullopt);
  std::vector<std::size_t> col;  // x, y, yaw, source, destination
  std::size_t needed = 0, first_unmatched = 0, duplicates = 0, first_duplicate = 0;
  std::int64_t unmatched_source = 0, unmatched_destination = 0;
  csv.for_each([&](std::size_t line_no, const std::vector<std::string_view>& fields) {
    if (col.empty()) {
      col = column_indices(csv, line_no, fields,
                           {"x", "y", "yaw", "source_radar_timestamp", "destination_radar_timestamp"},
                           kExpected);
      needed = *std::max_element(col.begin(), col.end()) + 1;
      return;
    }
    require_fields(csv, line_no, fields, needed);
    const Pose2 row{field<double>(csv, line_no, fields, col[0], "x"),
                    field<double>(csv, line_no, fields, col[1], "y"),
                    wrap_angle(field<double>(csv, line_no, fields, col[2], "yaw"))};
    const auto source = field<std::int64_t>(csv, line_no, fields, col[3], "source_radar_timestamp");
    const auto destination =
        field<std::int64_t>(csv, line_no, fields, col[4], "destination_radar_timestamp");
    ++gt.rows;
    const auto s = index_of(stamps, source), d = index_of(stamps, destination);
    std::size_t later = 0;
    Pose2 motion;  // T_{later-1 <- later}
    if (s && d && *s == *d + 1) {
      later = *s;
      motion = row;  // T_{destination<-source}, source the later scan
    } else if (s && d && *d == *s + 1) {
      later = *d;
      motion = row.inverse();
    } else {
      if (gt.rows_unmatched++ == 0) {
        first_unmatched = line_no;
        unmatched_source = source;
        unmatched_destination = destination;
      }
      return;
    }
    if (gt.relative[later]) {
      if (duplicates++ == 0) first_duplicate = line_no;
      return;
    }
    gt.relative[later] = motion;
    ++gt.pairs_matched;
  });
  if (col.empty()) csv.fail(0, std::string("file has no header (expected ") + kExpected + ")");

  if (n > 0) gt.absolute[0] = Pose2::identity();
  for (std::size_t i = 1; i < n && gt.relative[i] && gt.absolute[i - 1]; ++i)
    gt.absolute[i] = *gt.absolute[i - 1] * *gt.relative[i];

  const std::string name = path.filename().string();
  if (gt.rows_unmatched > 0)
    gt.problems.push_back(name + ": " + plural(gt.rows_unmatched, "row matches", "rows match") +
                          " no consecutive scan pair (first at line " +
                          std::to_string(first_unmatched) + ": source_radar_timestamp " +
                          std::to_string(unmatched_source) + ", destination_radar_timestamp " +
                          std::to_string(unmatched_destination) + ")");
  if (duplicates > 0)
    gt.problems.push_back(name + ": " + plural(duplicates, "row repeats", "rows repeat") +
                          " a scan pair already given (first at line " +
                          std::to_string(first_duplicate) + "); the first row is used");
  report_nothing_matched(gt, path, gt.problems);
  report_missing_pairs(gt, stamps, gt.problems);
  return gt;
}

GroundTruth read_boreas_poses(const fs::path& path, std::span<const std::int64_t> stamps) {
  return parse_boreas_poses(read_file_text(path), path, stamps);
}

GroundTruth parse_boreas_poses(std::string_view text, const fs::path& path,
                               std::span<const std::int64_t> stamps) {
  constexpr const char* kExpected =
      "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
      "angvel_y,angvel_x";
  CsvReader csv(text, path);
  GroundTruth gt;
  std::vector<std::optional<Rigid3>> poses(stamps.size());
  std::vector<std::size_t> col;  // t, x, y, z, roll, pitch, heading
  std::size_t needed = 0, first_unmatched = 0, duplicates = 0, out_of_order = 0, out_of_order_line = 0;
  std::int64_t unmatched_stamp = 0, previous = 0;
  bool first_row = true;
  csv.for_each([&](std::size_t line_no, const std::vector<std::string_view>& fields) {
    if (col.empty()) {
      std::int64_t probe = 0;
      if (number_from_text(fields[0], probe)) {
        col = {0, 1, 2, 3, 7, 8, 9};  // no header: the documented column order
      } else {
        col = column_indices(csv, line_no, fields,
                             {"GPSTime", "easting", "northing", "altitude", "roll", "pitch", "heading"},
                             kExpected);
        needed = *std::max_element(col.begin(), col.end()) + 1;
        return;
      }
      needed = *std::max_element(col.begin(), col.end()) + 1;
    }
    require_fields(csv, line_no, fields, needed);
    const auto t = field<std::int64_t>(csv, line_no, fields, col[0], "GPSTime");
    const Rigid3 pose = from_boreas_pose(field<double>(csv, line_no, fields, col[1], "easting"),
                                         field<double>(csv, line_no, fields, col[2], "northing"),
                                         field<double>(csv, line_no, fields, col[3], "altitude"),
                                         field<double>(csv, line_no, fields, col[4], "roll"),
                                         field<double>(csv, line_no, fields, col[5], "pitch"),
                                         field<double>(csv, line_no, fields, col[6], "heading"));
    ++gt.rows;
    if (!first_row && t <= previous && out_of_order++ == 0) out_of_order_line = line_no;
    first_row = false;
    previous = t;
    const auto i = index_of(stamps, t);
    if (!i) {
      if (gt.rows_unmatched++ == 0) {
        first_unmatched = line_no;
        unmatched_stamp = t;
      }
      return;
    }
    if (poses[*i]) {
      ++duplicates;
      return;
    }
    poses[*i] = pose;
  });
  finish_from_absolute(poses, gt);

  const std::string name = path.filename().string();
  if (out_of_order > 0)
    gt.problems.push_back(name + ": non-monotonic stamps (" + plural(out_of_order, "row", "rows") +
                          " not later than the row before, first at line " +
                          std::to_string(out_of_order_line) + ")");
  if (gt.rows_unmatched > 0)
    gt.problems.push_back(name + ": " + plural(gt.rows_unmatched, "row matches", "rows match") +
                          " no scan (first at line " + std::to_string(first_unmatched) +
                          ": GPSTime " + std::to_string(unmatched_stamp) + ")");
  if (duplicates > 0)
    gt.problems.push_back(name + ": " + plural(duplicates, "row repeats", "rows repeat") +
                          " a scan's stamp; the first row is used");
  report_nothing_matched(gt, path, gt.problems);
  if (gt.pairs_matched > 0) report_scans_without_pose(poses, stamps, "", gt.problems);
  return gt;
}

GroundTruth read_mulran_poses(const fs::path& path, std::span<const std::int64_t> stamps,
                              const Pose2& sensor_in_vehicle, std::int64_t tolerance_us) {
  check_tolerance(tolerance_us);
  return parse_mulran_poses(read_file_text(path), path, stamps, sensor_in_vehicle, tolerance_us);
}

GroundTruth parse_mulran_poses(std::string_view text, const fs::path& path,
                               std::span<const std::int64_t> stamps, const Pose2& sensor_in_vehicle,
                               std::int64_t tolerance_us) {
  check_tolerance(tolerance_us);
  struct Row {
    std::int64_t t_us;
    Rigid3 pose;
  };
  CsvReader csv(text, path);
  GroundTruth gt;
  std::vector<Row> rows;
  std::size_t out_of_order = 0, out_of_order_line = 0;
  csv.for_each([&](std::size_t line_no, const std::vector<std::string_view>& fields) {
    std::int64_t t_ns = 0;
    if (rows.empty() && gt.rows == 0 && !number_from_text(fields[0], t_ns)) return;  // a header line
    if (fields.size() != 13)
      csv.fail(line_no, "has " + std::to_string(fields.size()) +
                            " fields, expected 13 (ns stamp and a row-major 3x4 pose)");
    t_ns = field<std::int64_t>(csv, line_no, fields, 0, "stamp");
    Row row{stamp_to_us(t_ns, StampUnit::nanoseconds), {}};
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 3; ++c)
        row.pose.R[r * 3 + c] = field<double>(csv, line_no, fields, 1 + r * 4 + c, "pose value");
      row.pose.t[r] = field<double>(csv, line_no, fields, 1 + r * 4 + 3, "pose value");
    }
    if (orthonormality_error(row.pose) > kMaxOrthonormalityError)
      csv.fail(line_no, "the 3x3 part is not a rotation matrix");
    ++gt.rows;
    if (!rows.empty() && row.t_us <= rows.back().t_us && out_of_order++ == 0) out_of_order_line = line_no;
    rows.push_back(row);
  });
  if (out_of_order > 0) {
    gt.problems.push_back(path.filename().string() + ": non-monotonic stamps (" +
                          plural(out_of_order, "row", "rows") +
                          " not later than the row before, first at line " +
                          std::to_string(out_of_order_line) + "); rows are used in time order");
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t_us < b.t_us; });
  }

  const Rigid3 extrinsic = lift_to_se3(sensor_in_vehicle);
  std::vector<std::optional<Rigid3>> poses(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    const std::int64_t t = stamps[i];
    const auto after = std::lower_bound(rows.begin(), rows.end(), t,
                                        [](const Row& r, std::int64_t s) { return r.t_us < s; });
    if (after != rows.end() && after->t_us == t) {
      poses[i] = after->pose * extrinsic;
    } else if (after != rows.end() && after != rows.begin()) {
      const Row& before = *(after - 1);
      if (t - before.t_us <= tolerance_us && after->t_us - t <= tolerance_us) {
        const double alpha = static_cast<double>(t - before.t_us) /
                             static_cast<double>(after->t_us - before.t_us);
        poses[i] = interpolate(before.pose, after->pose, alpha) * extrinsic;
      }
    }
  }
  finish_from_absolute(poses, gt);
  report_nothing_matched(gt, path, gt.problems);
  if (gt.pairs_matched > 0)
    report_scans_without_pose(
        poses, stamps,
        (" (outside global_pose.csv's time span, or no pose within " +
         number_text(static_cast<double>(tolerance_us) / 1e6) + " s on both sides)")
            .c_str(),
        gt.problems);
  return gt;
}

}  // namespace bfar::io
