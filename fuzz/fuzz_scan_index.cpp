// Scan index files (io/dataset_layout.hpp): the first byte picks Oxford's
// radar.timestamps (µs), MulRan's (ns) or RADIATE's Navtech_Polar.txt.
#include "bfar/io/dataset_layout.hpp"

#include "fuzz_support.hpp"

namespace {

void check(const std::vector<bfar::io::ScanIndexEntry>& entries) {
  for (std::size_t i = 1; i < entries.size(); ++i)
    bfar::fuzz::require(entries[i].line > entries[i - 1].line, "entries out of line order");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bfar::io;
  const bfar::fuzz::Selected input = bfar::fuzz::select(data, size);
  const std::string_view text = bfar::fuzz::as_text(input.bytes);
  bfar::fuzz::expect_only_documented_errors([&] {
    switch (input.selector % 3) {
      case 0:
        check(parse_stamp_index(text, "radar.timestamps", DatasetFormat::oxford,
                                StampUnit::microseconds));
        break;
      case 1:
        check(parse_stamp_index(text, "radar.timestamps", DatasetFormat::mulran,
                                StampUnit::nanoseconds));
        break;
      default:
        check(parse_radiate_index(text, "Navtech_Polar.txt"));
        break;
    }
  });
  return 0;
}
