// Writes the seed corpus of every fuzz target (one folder per target under
// the folder given) with the project's own writers, so the seeds are valid
// files of each format that the mutations start from. Targets whose first
// byte selects a variant (fuzz_support.hpp, select) get one seed per variant.
//   make_seeds <folder>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/dataset_preset.hpp"
#include "bfar/io/npy.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/io/png_gray.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> bytes_of(const fs::path& file) { return bfar::io::read_file_bytes(file); }

void write(const fs::path& file, char selector, const std::vector<std::uint8_t>& content) {
  std::string out(1, selector);
  out.append(content.begin(), content.end());
  bfar::io::write_text_atomically(file, out);
}

void write(const fs::path& file, const std::vector<std::uint8_t>& content) {
  bfar::io::write_text_atomically(file, std::string(content.begin(), content.end()));
}

std::vector<std::uint8_t> text(const std::string& s) { return {s.begin(), s.end()}; }

// A small scan: ramps, a few strong cells, one invalid azimuth.
bfar::ScanU8 small_scan(std::size_t azimuths, std::size_t bins, std::int64_t first_stamp) {
  bfar::ScanU8 scan = bfar::ScanU8::zeros(azimuths, bins);
  for (std::size_t a = 0; a < azimuths; ++a) {
    scan.timestamps_us[a] = first_stamp + static_cast<std::int64_t>(a) * 625;
    for (std::size_t b = 0; b < bins; ++b)
      scan.at(a, b) = static_cast<std::uint8_t>((a * 37 + b * 11) % 64 + (b % 7 == 3 ? 180 : 0));
  }
  scan.valid[1] = 0;
  return scan;
}

bfar::io::GrayImage gray(std::size_t width, std::size_t height) {
  bfar::io::GrayImage image{width, height, std::vector<std::uint8_t>(width * height)};
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = static_cast<std::uint8_t>((i * 13) % 251);
  return image;
}

// Encodes with the project's writers through a temporary file.
struct Encoded {
  std::vector<std::uint8_t> oxford, oxford_boreas_width, range_rows, azimuth_rows, npy_u8, npy_f32;
};

Encoded encode(const fs::path& temp) {
  Encoded e;
  const fs::path png = temp / "scan.png", npy = temp / "scan.npy";
  bfar::io::write_oxford_png(png, small_scan(8, 40, 1547131046353776));
  e.oxford = bytes_of(png);
  // 3360 bins: the width the automatic choice takes for Boreas (any_scan.hpp).
  bfar::io::write_oxford_png(png, small_scan(2, 3360, 1630582980000000));
  e.oxford_boreas_width = bytes_of(png);
  // MulRan / RADIATE: 400 azimuth columns x a few range rows.
  bfar::io::write_gray_png(png, gray(400, 6));
  e.range_rows = bytes_of(png);
  bfar::io::write_gray_png(png, gray(30, 400));
  e.azimuth_rows = bytes_of(png);
  const bfar::ScanU8 scan = small_scan(4, 16, 0);
  bfar::io::write_npy(npy, scan.data.data(), scan.azimuths, scan.bins);
  e.npy_u8 = bytes_of(npy);
  std::vector<float> values(scan.data.begin(), scan.data.end());
  values[5] = -3.25f;
  bfar::io::write_npy(npy, values.data(), scan.azimuths, scan.bins);
  e.npy_f32 = bytes_of(npy);
  return e;
}

// The stamps fuzz_ground_truth.cpp matches against: 1.00, 1.25, 1.50, 1.75 s.
const char* kOxfordGt =
    "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
    "destination_radar_timestamp\n"
    "1375000,1125000,2.40,-0.02,0,0,0,-0.011,1250000,1000000\n"
    "1625000,1375000,2.28,-0.01,0,0,0,-0.010,1500000,1250000\n"
    "1875000,1625000,2.31,0.003,0,0,0,0.002,1750000,1500000\n";
const char* kBoreasGt =
    "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
    "angvel_y,angvel_x\n"
    "1000000,10.0,20.0,1.0,2,0,0,3.14159,0.001,0.10,0,0,0\n"
    "1250000,10.5,20.05,1.0,2,0,0,3.14159,0.001,0.11,0,0,0\n"
    "1500000,11.0,20.1,1.0,2,0,0,3.14159,0.001,0.12,0,0,0\n"
    "1750000,11.5,20.2,1.0,2,0,0,3.14159,0.001,0.14,0,0,0\n";
const char* kMulranGt =
    "990000000,1,0,0,0.0,0,1,0,0.0,0,0,1,0\n"
    "1240000000,0.99995,-0.01,0,0.5,0.01,0.99995,0,0.01,0,0,1,0\n"
    "1490000000,0.9998,-0.02,0,1.0,0.02,0.9998,0,0.02,0,0,1,0\n"
    "1760000000,0.99955,-0.03,0,1.5,0.03,0.99955,0,0.04,0,0,1,0\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds <folder>\n");
    return 2;
  }
  try {
    const fs::path root = argv[1];
    const fs::path temp = root / ".encode";
    for (const char* target : {"oxford_png", "png_gray", "dataset_scan", "scan_file", "any_scan",
                               "npy", "ground_truth", "scan_index", "trajectory",
                               "detector_options"})
      fs::create_directories(root / target);
    fs::create_directories(temp);
    const Encoded e = encode(temp);
    fs::remove_all(temp);

    write(root / "oxford_png" / "oxford", e.oxford);
    write(root / "png_gray" / "range_rows", e.range_rows);
    write(root / "png_gray" / "azimuth_rows", e.azimuth_rows);
    // dataset_scan: selector = preset (0 Oxford, 1-2 Boreas, 3 Boreas-RT, 4 MulRan, 5 RADIATE).
    for (char p = 0; p < 4; ++p) write(root / "dataset_scan" / ("rows" + std::to_string(p)), p, e.oxford);
    write(root / "dataset_scan" / "mulran", 4, e.range_rows);
    write(root / "dataset_scan" / "radiate", 5, e.azimuth_rows);
    // scan_file: selector % 3 = automatic, oxford, npy.
    write(root / "scan_file" / "oxford", 0, e.oxford);
    write(root / "scan_file" / "npy_u8", 2, e.npy_u8);
    write(root / "scan_file" / "npy_f32", 0, e.npy_f32);
    // any_scan: selector % 6 = the path (any_scan fuzz target), automatic format.
    write(root / "any_scan" / "oxford", 0, e.oxford);
    write(root / "any_scan" / "boreas", 1, e.oxford_boreas_width);
    write(root / "any_scan" / "mulran", 2, e.range_rows);
    write(root / "any_scan" / "radiate", 3, e.azimuth_rows);
    write(root / "any_scan" / "by_size", 4, e.range_rows);
    write(root / "any_scan" / "npy", 5, e.npy_f32);
    write(root / "npy" / "u8", e.npy_u8);
    write(root / "npy" / "f32", e.npy_f32);
    write(root / "ground_truth" / "oxford", 0, text(kOxfordGt));
    write(root / "ground_truth" / "boreas", 1, text(kBoreasGt));
    write(root / "ground_truth" / "mulran", 2, text(kMulranGt));
    write(root / "scan_index" / "oxford", 0,
          text("1547131046353776 1\n1547131046606586 1\n1547131046858560 0\n"));
    write(root / "scan_index" / "mulran", 1,
          text("1567496784952532897\n1567496785202532897,x\n1567496785452532897\n"));
    write(root / "scan_index" / "radiate", 2,
          text("Frame: 000001 Time: 1574859771.744660272\n"
               "Frame: 000002 Time: 1574859771.977525228\n"));
    write(root / "trajectory" / "kitti",
          text("1 0 0 0 0 1 0 0 0 0 1 0\n0.99995 -0.01 0 2.4 0.01 0.99995 0 0.02 0 0 1 0\n"));
    write(root / "trajectory" / "tum",
          text("1547131046.353776 0 0 0 0 0 0 1\n1547131046.606586 2.4 0.02 0 0 0 0.005 "
               "0.99998\n"));
    write(root / "trajectory" / "boreas",
          text("1547131046353776 1 0 0 0 0 1 0 0 0 0 1 0\n"
               "1547131046606586,0.99995,0.01,0,-2.4,-0.01,0.99995,0,-0.02,0,0,1,0\n"));
    write(root / "detector_options" / "bfar", text("--detector\nbfar\n--train\n10\n--guard\n2\n--scale\n1.5"));
    write(root / "detector_options" / "cfar_os",
          text("--detector\ncfar\n--estimator\nos\n--rank\n15\n--pfa-ub\n1e-3"));
    write(root / "detector_options" / "tm", text("--estimator\ntm\n--trim\n2\n3\n--domain\npower"));
    write(root / "detector_options" / "kstrongest",
          text("--detector\nkstrongest\n--k\n5\n--zmin\n60\n--min-range\n2\n--max-range\n10"));
    write(root / "detector_options" / "fixed", text("--detector\nfixed\n--offset\n100\n--domain\namplitude"));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
}
