#include "bfar/io/dataset_preset.hpp"

#include <numbers>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::io {

const char* to_string(DatasetFormat format) noexcept {
  switch (format) {
    case DatasetFormat::oxford:
      return "oxford";
    case DatasetFormat::boreas:
      return "boreas";
    case DatasetFormat::mulran:
      return "mulran";
    case DatasetFormat::radiate:
      return "radiate";
  }
  return "unknown";
}

DatasetFormat parse_dataset_format(std::string_view text) {
  for (const DatasetFormat format : {DatasetFormat::oxford, DatasetFormat::boreas,
                                     DatasetFormat::mulran, DatasetFormat::radiate})
    if (text == to_string(format)) return format;
  throw ConfigError("format", std::string(text), "expected one of oxford, boreas, mulran, radiate");
}

const char* to_string(StampUnit unit) noexcept {
  switch (unit) {
    case StampUnit::microseconds:
      return "us";
    case StampUnit::nanoseconds:
      return "ns";
    case StampUnit::seconds:
      return "s";
  }
  return "unknown";
}

DatasetPreset oxford_preset() {
  DatasetPreset p;
  p.name = "oxford";
  p.format = DatasetFormat::oxford;
  // CFEAR's value; the Oxford SDK hard-codes 0.0432 (pass it as an override).
  p.resolution_m = 0.0438;
  p.bins = 3768;
  return p;
}

DatasetPreset boreas_preset(std::int64_t unix_time_s) {
  DatasetPreset p;
  p.stamp_instant = StampInstant::middle_azimuth;
  p.format = DatasetFormat::boreas;
  if (unix_time_s < kBoreasUpgradeUnixTime) {
    p.name = "boreas-cir204";
    p.resolution_m = 0.0596;
    p.bins = 3360;
  } else {
    p.name = "boreas";
    p.resolution_m = 0.04381;
    p.bins = 0;  // the upgraded firmware's bin count is taken from the scans
  }
  return p;
}

DatasetPreset boreas_rt_preset() {
  DatasetPreset p;
  p.stamp_instant = StampInstant::middle_azimuth;
  p.name = "boreas-rt";
  p.format = DatasetFormat::boreas;
  p.resolution_m = 0.0438;
  p.bins = kBoreasRtBins;
  p.flag_byte = FlagByte::chirp;
  p.range_offset_m = -0.31;
  return p;
}

DatasetPreset boreas_preset_for(std::int64_t unix_time_s, std::size_t bins) {
  if (bins == kBoreasRtBins && unix_time_s >= kBoreasRtEarliestUnixTime) return boreas_rt_preset();
  return boreas_preset(unix_time_s);
}

DatasetPreset mulran_preset() {
  DatasetPreset p;
  p.stamp_instant = StampInstant::end_of_sweep;
  p.name = "mulran";
  p.format = DatasetFormat::mulran;
  p.resolution_m = 0.0595238;
  p.bins = 3360;
  p.sweep = SweepDirection::negated;
  p.stamp_unit = StampUnit::nanoseconds;
  p.layout = RowLayout::range_rows;
  p.flag_byte = FlagByte::none;
  p.sensor_in_vehicle = Pose2{1.50, -0.04, 0.9 * std::numbers::pi / 180.0};
  return p;
}

DatasetPreset radiate_preset() {
  DatasetPreset p;
  p.stamp_instant = StampInstant::end_of_sweep;
  p.name = "radiate";
  p.format = DatasetFormat::radiate;
  p.resolution_m = 0.173611;  // 100 m over 576 bins
  p.bins = 576;
  p.stamp_unit = StampUnit::seconds;
  p.layout = RowLayout::range_rows;
  p.flag_byte = FlagByte::none;
  return p;
}

DatasetPreset default_preset(DatasetFormat format, std::int64_t unix_time_s) {
  switch (format) {
    case DatasetFormat::oxford:
      return oxford_preset();
    case DatasetFormat::boreas:
      return boreas_preset(unix_time_s);
    case DatasetFormat::mulran:
      return mulran_preset();
    case DatasetFormat::radiate:
      return radiate_preset();
  }
  return oxford_preset();
}

std::string_view to_string(StampInstant instant) noexcept {
  switch (instant) {
    case StampInstant::first_azimuth:
      return "first azimuth";
    case StampInstant::middle_azimuth:
      return "middle azimuth";
    case StampInstant::end_of_sweep:
      return "end of sweep";
  }
  return "first azimuth";
}

std::int64_t stamp_to_us(std::int64_t stamp, StampUnit unit) noexcept {
  switch (unit) {
    case StampUnit::microseconds:
      return stamp;
    case StampUnit::nanoseconds: {
      std::int64_t us = stamp / 1000;
      if (stamp % 1000 < 0) --us;  // floor for (unusual) negative stamps
      return us;
    }
    case StampUnit::seconds:
      return stamp * 1000000;
  }
  return stamp;
}

}  // namespace bfar::io
