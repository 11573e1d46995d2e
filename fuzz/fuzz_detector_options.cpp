// The detector configuration from command-line strings (apps/
// detector_options.hpp, every command that runs a detector): the input is the
// argument list, one argument per line. CLI11's parse errors and the
// library's ConfigError are the answers to bad options; an accepted
// configuration must then run on a small scan with the scalar oracle.
#include "bfar/apps/detector_options.hpp"

#include <string>
#include <vector>

#include "bfar/detector/detector.hpp"
#include "fuzz_support.hpp"

namespace {

std::vector<std::string> arguments(std::string_view text) {
  std::vector<std::string> args{"bfar-fuzz"};
  std::size_t pos = 0;
  while (pos <= text.size() && args.size() < 64) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    args.emplace_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return args;
}

// 6 azimuths x 300 bins (13 m at Oxford's resolution) of a fixed pattern.
const bfar::ScanU8& test_scan() {
  static const bfar::ScanU8 scan = [] {
    bfar::ScanU8 s = bfar::ScanU8::zeros(6, 300);
    for (std::size_t i = 0; i < s.data.size(); ++i)
      s.data[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 24);
    return s;
  }();
  return scan;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = arguments(bfar::fuzz::as_text({data, size}));
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  CLI::App app("fuzz");
  bfar::cli::DetectorOptions options;
  bfar::cli::add_detector_options(app, options,
                                  (size & 1) != 0 ? bfar::cli::DetectorDefaults::preset
                                                  : bfar::cli::DetectorDefaults::options);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Error&) {
    return 0;  // what the command line reports to the user
  }
  bfar::fuzz::expect_only_documented_errors([&] {
    const bfar::DetectorConfig config = bfar::cli::to_config(options);
    bfar::Detector detector(config, "scalar", bfar::OutputRequest{true, true, true});
    bfar::Detections out;
    detector.detect(test_scan().view(), out);
    bfar::fuzz::require(out.mask.size() == test_scan().data.size(), "mask not sized for the scan");
  });
  return 0;
}
