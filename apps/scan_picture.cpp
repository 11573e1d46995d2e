#include "bfar/apps/scan_picture.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/png_encode.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::size_t kMinSize = 16;
constexpr std::size_t kMaxSize = 8192;

double wrap_angle(double a) noexcept {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

// The scan-frame angle of azimuth a (see the file comment).
template <class T>
double azimuth_angle(const ScanView<T>& scan, std::size_t a, double sign) noexcept {
  return sign * (scan.angles_rad.empty() ? evenly_spaced_angle(a, scan.azimuths)
                                         : scan.angles_rad[a]);
}

// Maps an angle in [0, 2 pi) to the nearest azimuth, through a table of
// `cells` equal angular cells; an angle farther than two mean azimuth spacings
// from every azimuth (a gap in a partial sweep) maps to none.
class AzimuthTable {
 public:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  template <class T>
  AzimuthTable(const ScanView<T>& scan, double sign)
      : cells_(std::max<std::size_t>(4096, 16 * scan.azimuths)), table_(cells_, kNone) {
    std::vector<std::pair<double, std::size_t>> sorted(scan.azimuths);
    for (std::size_t a = 0; a < scan.azimuths; ++a)
      sorted[a] = {wrap_angle(azimuth_angle(scan, a, sign)), a};
    std::sort(sorted.begin(), sorted.end());
    const double gap = 2.0 * kTwoPi / static_cast<double>(scan.azimuths);
    for (std::size_t k = 0; k < cells_; ++k) {
      const double t = (static_cast<double>(k) + 0.5) * kTwoPi / static_cast<double>(cells_);
      const auto next = std::lower_bound(sorted.begin(), sorted.end(), std::pair(t, std::size_t{0}));
      // The neighbours on either side, across 0 / 2 pi where needed.
      const auto& above = next == sorted.end() ? sorted.front() : *next;
      const auto& below = next == sorted.begin() ? sorted.back() : *(next - 1);
      const double d_above = wrap_angle(above.first - t);
      const double d_below = wrap_angle(t - below.first);
      const auto& nearest = d_above < d_below ? above : below;
      if (std::min(d_above, d_below) <= gap) table_[k] = nearest.second;
    }
  }

  std::size_t operator()(double angle) const noexcept {
    const auto k = static_cast<std::size_t>(angle / kTwoPi * static_cast<double>(cells_));
    return table_[std::min(k, cells_ - 1)];
  }

 private:
  std::size_t cells_;
  std::vector<std::size_t> table_;
};

// lo and hi of the contrast stretch: quantiles of the cells of valid azimuths.
template <class T>
std::pair<double, double> stretch_limits(const ScanView<T>& scan, const PictureStyle& style) {
  std::vector<float> values;
  values.reserve(scan.azimuths * scan.bins);
  for (std::size_t a = 0; a < scan.azimuths; ++a)
    if (scan.is_valid(a)) values.insert(values.end(), scan.row(a), scan.row(a) + scan.bins);
  if (values.empty()) return {0.0, 1.0};
  const auto at = [&](double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return static_cast<double>(values[static_cast<std::size_t>(k)]);
  };
  const double lo = at(style.low_quantile);
  const double hi = at(style.high_quantile);
  return {lo, hi > lo ? hi : lo + 1.0};
}

void fill_disc(RgbImage& image, const PictureFrame& frame, double x, double y, int radius,
               Rgb colour) {
  const auto centre = frame.pixel_of(x, y);
  if (!centre) return;
  const auto c0 = static_cast<long>(centre->column), r0 = static_cast<long>(centre->row);
  const long n = static_cast<long>(image.width);
  for (long dr = -radius; dr <= radius; ++dr)
    for (long dc = -radius; dc <= radius; ++dc) {
      if (dr * dr + dc * dc > radius * radius + radius) continue;
      const long c = c0 + dc, r = r0 + dr;
      if (c >= 0 && r >= 0 && c < n && r < n)
        image.set(static_cast<std::size_t>(c), static_cast<std::size_t>(r), colour);
    }
}

// A segment between two points in continuous picture coordinates, one pixel wide.
void draw_line(RgbImage& image, double c0, double r0, double c1, double r1, Rgb colour) {
  const double steps = std::ceil(std::max(std::abs(c1 - c0), std::abs(r1 - r0)));
  const auto n = static_cast<long>(image.width);
  for (double i = 0.0; i <= steps; i += 1.0) {
    const double f = steps > 0.0 ? i / steps : 0.0;
    const double c = std::floor(c0 + f * (c1 - c0)), r = std::floor(r0 + f * (r1 - r0));
    if (c >= 0.0 && r >= 0.0 && c < static_cast<double>(n) && r < static_cast<double>(n))
      image.set(static_cast<std::size_t>(c), static_cast<std::size_t>(r), colour);
  }
}

void draw_rings(RgbImage& image, const PictureFrame& frame, double max_range_m,
                const PictureStyle& style) {
  if (style.ring_spacing_m < 0.0) return;
  const double step =
      style.ring_spacing_m > 0.0 ? style.ring_spacing_m : round_ring_spacing(style.range_m);
  const double farthest = std::min(max_range_m, style.range_m * std::numbers::sqrt2);
  for (double radius = step; radius <= farthest; radius += step) {
    // Samples half a pixel apart along the circle.
    const double samples = std::ceil(kTwoPi * radius * frame.pixels_per_m() * 2.0);
    for (double i = 0.0; i < samples; i += 1.0) {
      const double t = kTwoPi * i / samples;
      if (const auto p = frame.pixel_of(radius * std::cos(t), radius * std::sin(t)))
        image.set(p->column, p->row, style.ring);
    }
  }
}

RgbImage blank(std::size_t size) {
  RgbImage image;
  image.width = image.height = size;
  image.pixels.assign(size * size * 3, 0);
  return image;
}

}  // namespace

Rgb RgbImage::at(std::size_t column, std::size_t row) const noexcept {
  const std::uint8_t* p = pixels.data() + (row * width + column) * 3;
  return {p[0], p[1], p[2]};
}

void RgbImage::set(std::size_t column, std::size_t row, Rgb colour) noexcept {
  std::uint8_t* p = pixels.data() + (row * width + column) * 3;
  p[0] = colour.r;
  p[1] = colour.g;
  p[2] = colour.b;
}

void validate(const PictureStyle& s) {
  if (s.size_px < kMinSize || s.size_px > kMaxSize)
    throw ConfigError("size_px", std::to_string(s.size_px),
                      "must be between " + std::to_string(kMinSize) + " and " +
                          std::to_string(kMaxSize) + " pixels");
  if (!(s.range_m > 0.0) || !std::isfinite(s.range_m))
    throw ConfigError("range_m", number_text(s.range_m), "must be positive and finite");
  if (!(s.low_quantile >= 0.0 && s.low_quantile < s.high_quantile && s.high_quantile <= 1.0))
    throw ConfigError("low_quantile", number_text(s.low_quantile),
                      "needs 0 <= low_quantile < high_quantile (" + number_text(s.high_quantile) +
                          ") <= 1");
  if (!(s.gamma > 0.0) || !std::isfinite(s.gamma))
    throw ConfigError("gamma", number_text(s.gamma), "must be positive and finite");
  if (!std::isfinite(s.ring_spacing_m))
    throw ConfigError("ring_spacing_m", number_text(s.ring_spacing_m), "must be finite");
  if (!(s.normal_length_m >= 0.0) || !std::isfinite(s.normal_length_m))
    throw ConfigError("normal_length_m", number_text(s.normal_length_m),
                      "must be non-negative and finite");
  for (const auto& [field, radius] : {std::pair("dot_radius_px", s.dot_radius_px),
                                      std::pair("surface_radius_px", s.surface_radius_px)})
    if (radius < 0 || radius > 64)
      throw ConfigError(field, std::to_string(radius), "must be in [0, 64]");
}

template <class T>
double scan_max_range(const ScanView<T>& scan) noexcept {
  return static_cast<double>(scan.bins) * scan.resolution_m + scan.range_offset_m;
}

double round_ring_spacing(double range_m) noexcept {
  if (!(range_m > 0.0) || !std::isfinite(range_m)) return 1.0;
  for (double decade = 1.0;; decade *= 10.0)
    for (const double m : {1.0, 2.0, 2.5, 5.0}) {
      if (decade == 1.0 && m == 2.5) continue;  // 2.5 m only as 25, 250, ...
      if (range_m / (m * decade) <= 5.0) return m * decade;
    }
}

PictureFrame::PictureFrame(std::size_t size_px, double range_m) noexcept
    : size_(size_px),
      half_(static_cast<double>(size_px) / 2.0),
      scale_(static_cast<double>(size_px) / (2.0 * range_m)) {}

std::optional<PictureFrame::Pixel> PictureFrame::pixel_of(double x, double y) const noexcept {
  const double c = std::floor(column_of(y)), r = std::floor(row_of(x));
  const auto n = static_cast<double>(size_);
  if (!(c >= 0.0 && r >= 0.0 && c < n && r < n)) return std::nullopt;  // NaN too
  return Pixel{static_cast<std::size_t>(c), static_cast<std::size_t>(r)};
}

template <class T>
RgbImage draw_scan(const ScanView<T>& scan, const PictureStyle& style) {
  validate(style);
  validate_view(scan);
  if constexpr (std::is_same_v<T, float>) check_finite(scan);
  RgbImage image = blank(style.size_px);
  const PictureFrame frame(style.size_px, style.range_m);
  const double max_range = scan_max_range(scan);
  if (scan.azimuths == 0 || scan.bins == 0) {
    for (std::size_t row = 0; row < style.size_px; ++row)
      for (std::size_t column = 0; column < style.size_px; ++column)
        image.set(column, row, style.no_data);
    return image;
  }
  const AzimuthTable azimuth_of(scan, style.reverse_sweep ? -1.0 : 1.0);
  const auto [lo, hi] = stretch_limits(scan, style);
  const double metres_per_px = 1.0 / frame.pixels_per_m();
  const auto last_bin = static_cast<long>(scan.bins) - 1;
  for (std::size_t row = 0; row < style.size_px; ++row) {
    const double x = (frame.row_of(0.0) - (static_cast<double>(row) + 0.5)) * metres_per_px;
    for (std::size_t column = 0; column < style.size_px; ++column) {
      const double y = (frame.column_of(0.0) - (static_cast<double>(column) + 0.5)) * metres_per_px;
      const double r = std::hypot(x, y);
      const std::size_t a = azimuth_of(wrap_angle(std::atan2(y, x)));
      if (r < scan.range_offset_m || r >= max_range || a == AzimuthTable::kNone ||
          !scan.is_valid(a)) {
        image.set(column, row, style.no_data);
        continue;
      }
      // Bins whose centre ((b + 0.5) res + offset) lies within r +- half a pixel.
      const double u = (r - scan.range_offset_m) / scan.resolution_m - 0.5;
      const double half = 0.5 * metres_per_px / scan.resolution_m;
      auto first = static_cast<long>(std::ceil(u - half));
      auto last = static_cast<long>(std::floor(u + half));
      if (first > last) first = last = static_cast<long>(std::floor(u + 0.5));  // the nearest
      first = std::clamp(first, 0L, last_bin);
      last = std::clamp(last, 0L, last_bin);
      const T* cells = scan.row(a);
      const double v = static_cast<double>(*std::max_element(cells + first, cells + last + 1));
      const double level = std::pow(std::clamp((v - lo) / (hi - lo), 0.0, 1.0), style.gamma);
      const auto g = static_cast<std::uint8_t>(std::lround(255.0 * level));
      image.set(column, row, {g, g, g});
    }
  }
  draw_rings(image, frame, max_range, style);
  return image;
}

template <class T>
std::size_t draw_detections(RgbImage& image, const ScanView<T>& scan, const Detections& detections,
                            const PictureStyle& style) {
  validate(style);
  if (image.width != style.size_px || image.height != style.size_px)
    throw InputError("draw_detections: the picture is " + std::to_string(image.width) + " x " +
                     std::to_string(image.height) + ", the style " +
                     std::to_string(style.size_px) + " px");
  if (detections.azimuths != scan.azimuths || detections.bins != scan.bins)
    throw InputError("draw_detections: detections of a " + std::to_string(detections.azimuths) +
                     " x " + std::to_string(detections.bins) + " scan, the scan is " +
                     std::to_string(scan.azimuths) + " x " + std::to_string(scan.bins));
  const PictureFrame frame(style.size_px, style.range_m);
  const double sign = style.reverse_sweep ? -1.0 : 1.0;
  std::size_t drawn = 0;
  for (const Detection& d : detections.points) {
    if (d.azimuth >= scan.azimuths || d.bin >= scan.bins)
      throw InputError("draw_detections: detection at azimuth " + std::to_string(d.azimuth) +
                       ", bin " + std::to_string(d.bin) + " lies outside the scan");
    const double angle = azimuth_angle(scan, d.azimuth, sign);
    const double range = scan.range_of_bin(d.bin);
    const double x = range * std::cos(angle), y = range * std::sin(angle);
    if (!frame.pixel_of(x, y)) continue;
    fill_disc(image, frame, x, y, style.dot_radius_px, style.detection);
    ++drawn;
  }
  return drawn;
}

std::size_t draw_surface_points(RgbImage& image, std::span<const odometry::SurfacePoint> points,
                                const PictureStyle& style) {
  validate(style);
  const PictureFrame frame(style.size_px, style.range_m);
  for (const auto& p : points) {  // normals first, so the points stay on top
    const Eigen::Vector2d tip = p.mean + style.normal_length_m * p.normal;
    draw_line(image, frame.column_of(p.mean.y()), frame.row_of(p.mean.x()),
              frame.column_of(tip.y()), frame.row_of(tip.x()), style.normal);
  }
  std::size_t drawn = 0;
  for (const auto& p : points) {
    if (!frame.pixel_of(p.mean.x(), p.mean.y())) continue;
    fill_disc(image, frame, p.mean.x(), p.mean.y(), style.surface_radius_px, style.surface);
    ++drawn;
  }
  return drawn;
}

void draw_sensor(RgbImage& image, const PictureStyle& style) {
  validate(style);
  const PictureFrame frame(style.size_px, style.range_m);
  const int radius = std::max(2, static_cast<int>(style.size_px / 250));
  fill_disc(image, frame, 0.0, 0.0, radius, style.sensor);
  const double tick_px = 4.0 * radius;
  draw_line(image, frame.column_of(0.0), frame.row_of(0.0), frame.column_of(0.0),
            frame.row_of(0.0) - tick_px, style.sensor);
}

void write_picture_png(const std::filesystem::path& path, const RgbImage& image) {
  if (image.width == 0 || image.height == 0 || image.pixels.size() != image.width * image.height * 3)
    throw InputError("write_picture_png: " + std::to_string(image.pixels.size()) +
                     " bytes for a " + std::to_string(image.width) + " x " +
                     std::to_string(image.height) + " RGB picture");
  io::write_atomically(path, [&](const std::filesystem::path& temp) {
    std::string error;
    if (!io::write_rgb8_png(temp.c_str(), image.pixels.data(), image.width, image.height, error))
      throw IoError(temp.string(), error);
  });
}

template double scan_max_range(const ScanViewU8&) noexcept;
template double scan_max_range(const ScanViewF32&) noexcept;
template RgbImage draw_scan(const ScanViewU8&, const PictureStyle&);
template RgbImage draw_scan(const ScanViewF32&, const PictureStyle&);
template std::size_t draw_detections(RgbImage&, const ScanViewU8&, const Detections&,
                                     const PictureStyle&);
template std::size_t draw_detections(RgbImage&, const ScanViewF32&, const Detections&,
                                     const PictureStyle&);

}  // namespace bfar::cli
