#include "bfar/eval/trajectory_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "bfar/eval/se2_conversions.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/number_text.hpp"

namespace bfar::eval {
namespace {

constexpr std::size_t expected_numbers(TrajectoryFormat format) noexcept {
  switch (format) {
    case TrajectoryFormat::kitti: return 12;
    case TrajectoryFormat::tum: return 8;
    case TrajectoryFormat::boreas: return 13;
  }
  return 0;
}

bool is_separator(char c) noexcept { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

/// Splits one line into its tokens (runs of separators count as one).
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Calls `visit(line_number, tokens)` for every pose line of `text`.
template <class Visit>
void for_each_pose_line(std::string_view text, Visit&& visit) {
  std::vector<std::string_view> tokens;
  std::size_t line_number = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    split_tokens(line, tokens);
    if (tokens.empty() || tokens.front().front() == '#') continue;
    if (!visit(line_number, tokens)) return;
  }
}

std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }

double parse_number(std::string_view token, std::size_t value_index, std::size_t line,
                    const std::string& name) {
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range)
    throw IoError(name, at_line(line) + "value " + std::to_string(value_index + 1) + " ('" +
                            std::string(token) + "') is out of range");
  if (ec != std::errc() || ptr != token.data() + token.size())
    throw IoError(name, at_line(line) + "value " + std::to_string(value_index + 1) + " ('" +
                            std::string(token) + "') is not a number");
  if (!std::isfinite(value))
    throw IoError(name, at_line(line) + "value " + std::to_string(value_index + 1) +
                            " is not finite (" + std::string(token) + ")");
  return value;
}

/// Seconds as decimal text -> microseconds, rounded to nearest. The digits are
/// read as integers so that 1305031102.175304 gives exactly 1305031102175304
/// (a double holds only ~16 significant digits). Exponent forms go through a
/// double. nullopt if `token` is not a finite number or overflows int64.
std::optional<std::int64_t> seconds_to_us(std::string_view token) {
  if (token.find_first_of("eE") != std::string_view::npos || token.find("inf") != token.npos ||
      token.find("nan") != token.npos) {
    double seconds = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), seconds);
    if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(seconds) ||
        std::abs(seconds) > 9.0e12)
      return std::nullopt;
    return std::llround(seconds * 1e6);
  }
  bool negative = false;
  std::string_view rest = token;
  if (!rest.empty() && (rest.front() == '-' || rest.front() == '+')) {
    negative = rest.front() == '-';
    rest.remove_prefix(1);
  }
  // One sign at most: from_chars below would take a second '-' ("+-5"), and
  // a negative `seconds` escapes the overflow check (found by fuzz_trajectory).
  if (!rest.empty() && (rest.front() == '-' || rest.front() == '+')) return std::nullopt;
  const std::size_t dot = rest.find('.');
  const std::string_view whole = rest.substr(0, dot);
  const std::string_view fraction = dot == rest.npos ? std::string_view() : rest.substr(dot + 1);
  if (whole.empty() && fraction.empty()) return std::nullopt;
  std::int64_t seconds = 0;
  if (!whole.empty()) {
    const auto [ptr, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
    if (ec != std::errc() || ptr != whole.data() + whole.size()) return std::nullopt;
  }
  std::int64_t micro = 0;
  for (std::size_t i = 0; i < fraction.size(); ++i) {
    const char c = fraction[i];
    if (c < '0' || c > '9') return std::nullopt;
    if (i < 6) micro = micro * 10 + (c - '0');
    if (i == 6 && c >= '5') ++micro;  // round to nearest on the 7th digit
  }
  for (std::size_t i = fraction.size(); i < 6; ++i) micro *= 10;
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max() / 1'000'000 - 1;
  if (seconds > kMax) return std::nullopt;
  const std::int64_t us = seconds * 1'000'000 + micro;
  return negative ? -us : us;
}

std::int64_t parse_integer_us(std::string_view token, std::size_t line, const std::string& name) {
  std::int64_t value = 0;
  if (!number_from_text(token, value))
    throw IoError(name, at_line(line) + "timestamp '" + std::string(token) +
                            "' is not an integer number of microseconds");
  return value;
}

Matrix3x4 checked_matrix(const double* values, std::size_t line, const std::string& name) {
  Matrix3x4 m;
  for (std::size_t k = 0; k < 12; ++k) m[k] = values[k];
  const double error = orthonormality_error(m);
  if (!(error <= kRotationTolerance))
    throw IoError(name, at_line(line) + "the rotation is not orthonormal (max |R^T R - I| = " +
                            number_text(error) + ")");
  const double det = rotation_determinant(m);
  if (det <= 0.0)
    throw IoError(name, at_line(line) + "the rotation is a reflection (det = " +
                            number_text(det) + ")");
  return m;
}

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_matrix(std::string& out, const Matrix3x4& m) {
  for (std::size_t k = 0; k < 12; ++k) {
    if (k > 0) out += ' ';
    append_number(out, m[k] == 0.0 ? 0.0 : m[k]);  // no "-0"
  }
}

/// "1305031102.175304" from microseconds, exactly.
void append_seconds(std::string& out, std::int64_t us) {
  // Magnitudes as unsigned so that INT64_MIN does not overflow.
  const bool negative = us < 0;
  const std::uint64_t magnitude =
      negative ? std::uint64_t{0} - static_cast<std::uint64_t>(us) : static_cast<std::uint64_t>(us);
  std::string micro = std::to_string(magnitude % 1'000'000);
  if (negative) out += '-';
  out += std::to_string(magnitude / 1'000'000);
  out += '.';
  out.append(6 - micro.size(), '0');
  out += micro;
}

}  // namespace

TrajectoryFormat parse_trajectory_format(std::string_view text, std::string_view field) {
  if (text == "kitti") return TrajectoryFormat::kitti;
  if (text == "tum") return TrajectoryFormat::tum;
  if (text == "boreas") return TrajectoryFormat::boreas;
  throw ConfigError(std::string(field), std::string(text), "expected kitti, tum or boreas");
}

std::string_view format_name(TrajectoryFormat format) noexcept {
  switch (format) {
    case TrajectoryFormat::kitti: return "kitti";
    case TrajectoryFormat::tum: return "tum";
    case TrajectoryFormat::boreas: return "boreas";
  }
  return "?";
}

bool has_timestamps(TrajectoryFormat format) noexcept { return format != TrajectoryFormat::kitti; }

TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path) {
  return detect_trajectory_format_of(io::read_file_text(path), path.string());
}

TrajectoryFormat detect_trajectory_format_of(std::string_view text, std::string_view name) {
  const std::string path(name);
  std::optional<std::size_t> count, line_of_count;
  for_each_pose_line(text, [&](std::size_t line, const std::vector<std::string_view>& tokens) {
    count = tokens.size();
    line_of_count = line;
    return false;
  });
  if (!count) throw IoError(path, "no poses");
  for (const TrajectoryFormat f :
       {TrajectoryFormat::kitti, TrajectoryFormat::tum, TrajectoryFormat::boreas})
    if (expected_numbers(f) == *count) return f;
  throw IoError(path, at_line(*line_of_count) + std::to_string(*count) +
                                   " numbers match no trajectory format (kitti 12, tum 8, "
                                   "boreas 13)");
}

Trajectory parse_trajectory(std::string_view text, TrajectoryFormat format, std::string_view name) {
  const std::string who(name);
  const std::size_t want = expected_numbers(format);
  Trajectory out;
  double values[13];
  std::size_t previous_line = 0;
  for_each_pose_line(text, [&](std::size_t line, const std::vector<std::string_view>& tokens) {
    if (tokens.size() != want)
      throw IoError(who, at_line(line) + "expected " + std::to_string(want) + " numbers, got " +
                             std::to_string(tokens.size()));
    std::optional<std::int64_t> stamp;
    std::size_t first_value = 0;
    if (format == TrajectoryFormat::tum) {
      stamp = seconds_to_us(tokens[0]);
      if (!stamp)
        throw IoError(who, at_line(line) + "timestamp '" + std::string(tokens[0]) +
                               "' is not a finite number of seconds");
      first_value = 1;
    } else if (format == TrajectoryFormat::boreas) {
      stamp = parse_integer_us(tokens[0], line, who);
      first_value = 1;
    }
    for (std::size_t k = first_value; k < want; ++k)
      values[k - first_value] = parse_number(tokens[k], k, line, who);

    io::Pose2 pose;
    if (format == TrajectoryFormat::tum) {
      // Scaled by its largest component first: any finite non-zero norm is
      // accepted, and components near 1e308 would overflow the norm and the
      // yaw's products to inf and NaN (found by fuzz/fuzz_trajectory.cpp).
      const double big = std::max({std::abs(values[3]), std::abs(values[4]), std::abs(values[5]),
                                   std::abs(values[6])});
      const Quaternion q = big > 0.0 ? Quaternion{values[3] / big, values[4] / big,
                                                  values[5] / big, values[6] / big}
                                     : Quaternion{0.0, 0.0, 0.0, 0.0};
      const double n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
      if (!(big * std::sqrt(n2) > 1e-6)) throw IoError(who, at_line(line) + "the quaternion is zero");
      pose = {values[0], values[1], quaternion_yaw(q)};
    } else {
      const Matrix3x4 m = checked_matrix(values, line, who);
      // Boreas stores T_{radar_i<-world}: invert in 3-D, then project.
      pose = project_to_se2(format == TrajectoryFormat::boreas ? invert_rigid(m) : m);
    }
    // Finite numbers can still give an infinite pose: inverting a Boreas
    // pose whose translation is near 1e308 overflows.
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
      throw IoError(who, at_line(line) + "the pose is not finite once converted (values too large)");
    if (stamp) {
      if (!out.stamps_us.empty() && *stamp <= out.stamps_us.back())
        throw IoError(who, at_line(line) + "timestamp " + std::to_string(*stamp) +
                               " us is not after the previous one (" +
                               std::to_string(out.stamps_us.back()) + " us, line " +
                               std::to_string(previous_line) + ")");
      out.stamps_us.push_back(*stamp);
    }
    out.poses.push_back(pose);
    previous_line = line;
    return true;
  });
  if (out.empty()) throw IoError(who, "no poses");
  return out;
}

Trajectory read_trajectory(const std::filesystem::path& path, TrajectoryFormat format) {
  return parse_trajectory(io::read_file_text(path), format, path.string());
}

std::string format_trajectory(const Trajectory& trajectory, TrajectoryFormat format) {
  validate(trajectory, "trajectory");
  if (has_timestamps(format) && !trajectory.has_stamps() && !trajectory.empty())
    throw InputError("trajectory: the " + std::string(format_name(format)) +
                     " format needs a timestamp per pose, and the trajectory has none");
  std::string out;
  out.reserve(trajectory.size() * 200);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const io::Pose2& p = trajectory.poses[i];
    switch (format) {
      case TrajectoryFormat::kitti: append_matrix(out, to_matrix3x4(p)); break;
      case TrajectoryFormat::tum: {
        const Quaternion q = yaw_quaternion(p.yaw);
        append_seconds(out, trajectory.stamps_us[i]);
        for (const double v : {p.x, p.y, 0.0, q.x, q.y, q.z, q.w}) {
          out += ' ';
          append_number(out, v == 0.0 ? 0.0 : v);
        }
        break;
      }
      case TrajectoryFormat::boreas:
        out += std::to_string(trajectory.stamps_us[i]);
        out += ' ';
        append_matrix(out, to_matrix3x4(p.inverse()));
        break;
    }
    out += '\n';
  }
  return out;
}

void write_trajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                      TrajectoryFormat format) {
  // Formatted first: an unrepresentable trajectory fails before the disk is touched.
  const std::string text = format_trajectory(trajectory, format);
  io::write_text_atomically(path, text);
}

}  // namespace bfar::eval
