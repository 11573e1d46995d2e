// One scan file of any dataset (io/any_scan.hpp, what `bfar detect` reads):
// the first byte picks the file's path (which folder and file-name stamp the
// automatic choice sees; nothing is read from it) and the format.
#include "bfar/io/any_scan.hpp"

#include <array>
#include <variant>

#include "fuzz_support.hpp"
#include "png_crc.hpp"

namespace {

// Paths under a folder that does not exist, so no Boreas applanix/ is found.
constexpr std::array<const char*, 6> kPaths = {
    "/nonexistent/oxford/radar/1547131046353776.png",
    "/nonexistent/boreas-2021-09-02-11-42/radar/1630582980000000.png",
    "/nonexistent/mulran/polar/1567496784952532897.png",
    "/nonexistent/radiate/Navtech_Polar/000001.png",
    "/nonexistent/scan.png",
    "/nonexistent/scan.npy"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bfar::fuzz::Selected input = bfar::fuzz::select(data, size);
  const std::vector<std::uint8_t> content = bfar::fuzz::with_png_crcs(input.bytes);
  bfar::io::AnyScanOptions options;
  // Mostly automatic (the choice is what is fuzzed), sometimes forced.
  const unsigned format = (input.selector >> 3) % 12;
  if (format < 6) options.format = static_cast<bfar::io::AnyScanFormat>(format);
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::io::AnyScanFile file =
        bfar::io::decode_any_scan(content, kPaths[input.selector % kPaths.size()], options);
    std::visit([](const auto& s) { bfar::fuzz::check_scan(s); }, file.scan);
    bfar::fuzz::require(file.format != bfar::io::AnyScanFormat::automatic,
                        "the format used is 'automatic'");
    bfar::fuzz::require(!file.preset.empty(), "no preset named");
  });
  return 0;
}
