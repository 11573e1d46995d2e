// Bird's-eye pictures of one polar radar scan (`bfar show`): the scan
// resampled to Cartesian as a grayscale background, range rings, its
// detections and the odometry's oriented surface points drawn over it, in an
// RGB buffer, and that buffer written as a PNG.
//
// Frame: the scan's own, x forward = up in the picture, y left = left in the
// picture, the sensor in the centre. A picture of `size_px` x `size_px`
// pixels shows [-range_m, range_m] in x and y; the point (x, y) falls in
// column floor(size/2 - y s) and row floor(size/2 - x s), s = size / (2 range)
// pixels per metre (PictureFrame::pixel_of). A scan's point of bin b at azimuth
// a is at range scan.range_of_bin(b) and angle theta = scan.angles_rad[a]
// (evenly spaced when the view has none), negated with reverse_sweep, at
// (range cos theta, range sin theta): the points of odometry/features.hpp.
//
// Background: each pixel takes the azimuth nearest its angle and the
// brightest bin whose centre lies within the pixel's radial extent (the
// nearest bin when a pixel is smaller than a bin), so a thin strong return
// survives the downsampling. Values go through a contrast stretch,
// g = 255 ((v - lo) / (hi - lo))^gamma clamped to [0, 255], lo and hi the
// low_quantile and high_quantile of the scan's cells (valid azimuths), so the
// speckle floor is visible and the strong returns saturate. Pixels beyond the
// scan's last bin, nearer than its first or on an invalid azimuth get the
// no-data colour.
//
// Contract: pure functions of their arguments; nothing prints. validate()
// throws ConfigError naming the PictureStyle field; the drawing functions
// throw what validate() throws and InputError for an inconsistent scan view,
// a non-finite float cell or detections of another shape; write_picture_png throws IoError naming the
// file and writes atomically (io/atomic_file.hpp): a failure leaves no file.
// Thread-safe (no shared state).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "bfar/core/detections.hpp"
#include "bfar/core/scan.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::cli {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// `height` rows of `width` RGB pixels, 3 bytes each, packed.
struct RgbImage {
  std::size_t width = 0;
  std::size_t height = 0;
  std::vector<std::uint8_t> pixels;

  Rgb at(std::size_t column, std::size_t row) const noexcept;
  void set(std::size_t column, std::size_t row, Rgb colour) noexcept;
};

struct PictureStyle {
  std::size_t size_px = 1000;  ///< the picture is size_px x size_px, in [16, 8192]
  double range_m = 80.0;       ///< half its width, metres (> 0, finite)
  bool reverse_sweep = false;  ///< negate the scan's angles (OdometryConfig::reverse_sweep)
  double low_quantile = 0.75;  ///< of the scan's cells: drawn black
  double high_quantile = 0.999;  ///< of the scan's cells: drawn white
  double gamma = 0.6;          ///< < 1 lifts the speckle
  double ring_spacing_m = 0.0;   ///< range rings every so many metres; 0: a round step; < 0: none
  double normal_length_m = 1.0;  ///< surface normals' segments
  int dot_radius_px = 1;         ///< detections: discs of this radius
  int surface_radius_px = 2;     ///< surface points: discs of this radius, over the detections
  Rgb no_data{20, 20, 34};
  Rgb ring{48, 72, 130};
  Rgb detection{255, 40, 40};
  Rgb surface{40, 230, 60};
  Rgb normal{170, 255, 150};
  Rgb sensor{255, 210, 0};
};

/// Throws ConfigError("size_px" | "range_m" | "low_quantile" | ..., value, why).
void validate(const PictureStyle& style);

/// The farthest range a scan covers: the far edge of its last bin.
template <class T>
double scan_max_range(const ScanView<T>& scan) noexcept;

/// The ring step used when ring_spacing_m is 0: the smallest of 1, 2, 5, 10,
/// 20, 25, 50, 100, ... metres that gives at most five rings within `range_m`.
double round_ring_spacing(double range_m) noexcept;

/// Metres to pixels (see the file comment).
class PictureFrame {
 public:
  struct Pixel {
    std::size_t column = 0, row = 0;
  };
  PictureFrame(std::size_t size_px, double range_m) noexcept;
  /// The pixel (x, y) falls in; nullopt outside the picture.
  std::optional<Pixel> pixel_of(double x, double y) const noexcept;
  double pixels_per_m() const noexcept { return scale_; }
  /// Continuous picture coordinates (column, row) of (x, y), unclamped.
  double column_of(double y) const noexcept { return half_ - y * scale_; }
  double row_of(double x) const noexcept { return half_ - x * scale_; }

 private:
  std::size_t size_;
  double half_, scale_;
};

/// The background (see the file comment) with range rings.
template <class T>
RgbImage draw_scan(const ScanView<T>& scan, const PictureStyle& style);

/// Draws each detection as a disc at its polar position; returns how many fall
/// inside the picture.
template <class T>
std::size_t draw_detections(RgbImage& image, const ScanView<T>& scan, const Detections& detections,
                            const PictureStyle& style);

/// Draws each surface point (scan frame) as a disc with its normal as a
/// segment of normal_length_m from it; returns how many fall inside the
/// picture. Drawn after the detections, they cover some of them.
std::size_t draw_surface_points(RgbImage& image, std::span<const odometry::SurfacePoint> points,
                                const PictureStyle& style);

/// The sensor: a small disc in the centre with a tick pointing forward (up).
void draw_sensor(RgbImage& image, const PictureStyle& style);

/// Writes `image` as an 8-bit RGB PNG, atomically.
void write_picture_png(const std::filesystem::path& path, const RgbImage& image);

}  // namespace bfar::cli
