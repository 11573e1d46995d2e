// Trajectory files read by `bfar eval` (eval/trajectory_io.hpp): the format
// detected from the content, then the content read in each of KITTI, TUM and
// Boreas; what is read must be valid and write back.
#include "bfar/eval/trajectory_io.hpp"

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bfar::eval;
  const std::string_view text = bfar::fuzz::as_text({data, size});
  bfar::fuzz::expect_only_documented_errors(
      [&] { (void)detect_trajectory_format_of(text, "fuzz.txt"); });
  for (const TrajectoryFormat format :
       {TrajectoryFormat::kitti, TrajectoryFormat::tum, TrajectoryFormat::boreas}) {
    Trajectory trajectory;
    bool read = false;
    bfar::fuzz::expect_only_documented_errors([&] {
      trajectory = parse_trajectory(text, format, "fuzz.txt");
      read = true;
    });
    if (!read) continue;
    // What was read satisfies validate() and can be written back: an error
    // here is the reader breaking its contract, not bad input.
    try {
      validate(trajectory, "fuzz.txt");
      if (!trajectory.empty()) (void)format_trajectory(trajectory, format);
    } catch (const bfar::Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      bfar::fuzz::broken("a trajectory read from a file is not valid or cannot be written");
    }
  }
  return 0;
}
