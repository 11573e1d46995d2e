// The faults a long `bfar odometry` run meets, against the built binary
// (issue #16 item 3): Ctrl-C mid-run (the scans done are written, valid, and
// the exit status says so), an unwritable --out (fails before the run), a
// full disk while writing (a clear error naming the file, nothing
// half-written, complete outputs kept), a sequence still being recorded (its
// last file truncated), a missing scan and a backward time jump. The
// sequence is the grid tests' cached 16-scan urban drive.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "../eval/grid_test_support.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/io/oxford_png.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using bfar::test::CliResult;
using bfar::test::count_lines;
using bfar::test::slurp;

constexpr std::size_t kFrames = bfar::eval::test::kGridTestFrames;  // 16

class CliFaults : public bfar::eval::test::GridScratchTest {
 protected:
  static void SetUpTestSuite() { source_ = bfar::eval::test::grid_test_sequence(1); }
  // A private copy of the sequence (tests damage it).
  fs::path copy_sequence(const std::string& name) const {
    const fs::path dst = dir_ / name;
    fs::copy(source_, dst, fs::copy_options::recursive);
    return dst;
  }
  static std::vector<fs::path> scans_of(const fs::path& seq) {
    std::vector<fs::path> scans;
    for (const auto& e : fs::directory_iterator(seq / "radar"))
      if (e.path().extension() == ".png") scans.push_back(e.path());
    std::sort(scans.begin(), scans.end());
    return scans;
  }
  static CliResult bfar(const std::string& args, int expect_signal = 0) {
    return bfar::test::run_command(std::string(BFAR_EXE) + " " + args, expect_signal);
  }
  static std::string odometry(const fs::path& seq, const fs::path& out) {
    // No plot: matplotlib would take most of each run's time.
    return "odometry " + seq.string() + " --out " + out.string() +
           " --quiet --no-plot --threads 1 --lengths 10 --step 1";
  }
  // Files whose names say they are unfinished temporaries (io/atomic_file.hpp).
  static std::size_t temporaries_in(const fs::path& dir) {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      n += e.path().filename().string().find(".tmp.") != std::string::npos;
    return n;
  }
  static inline fs::path source_;
};

TEST_F(CliFaults, CtrlCWritesTheScansDoneAsAValidPrefixAndExits130) {
  // Scan 10 of the copy is a FIFO: the run cannot pass it before the test
  // feeds it, so the interrupt always lands mid-run.
  const fs::path seq = copy_sequence("live");
  const fs::path fifo = scans_of(seq)[10];
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const fs::path out = dir_ / "out";
  const auto run = bfar::test::start_command(std::string(BFAR_EXE) + " " + odometry(seq, out), dir_);
  // A writer can open the FIFO once the reader has: scans 0-9 are decoded by
  // then. The test never writes into it: after Ctrl-C, the scan being read
  // is dropped (here it ends empty, as a file being recorded may).
  ::signal(SIGPIPE, SIG_IGN);
  int fd = -1;
  for (int i = 0; i < 6000 && fd < 0 && !bfar::test::has_exited(run); ++i) {
    fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GE(fd, 0) << "bfar never opened scan 10: " << slurp(run.err);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let it take the decoded scans
  ASSERT_EQ(::kill(run.pid, SIGINT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the handler has run by now
  ::close(fd);
  const CliResult r = bfar::test::finish_command(run);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted: stopped after"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;

  // The trajectory of the scans done, exactly those of a run told to stop there.
  const std::string est = slurp(out / "live" / "est_tum.txt");
  const std::size_t done = count_lines(est);
  std::printf("interrupted after %zu of %zu scans\n", done, kFrames);
  EXPECT_GE(done, 1u);
  EXPECT_LE(done, 11u);  // never past the scan the interrupt held back
  const auto metrics = nlohmann::json::parse(slurp(out / "live" / "metrics.json"));
  EXPECT_EQ(metrics["interrupted"], true);
  EXPECT_EQ(metrics["frames"], done);
  const fs::path whole = dir_ / "whole";
  const CliResult ref = bfar(odometry(source_, whole) + " --frames " + std::to_string(done));
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_EQ(est, slurp(whole / source_.filename() / "est_tum.txt"));
  EXPECT_EQ(temporaries_in(out), 0u);
}

TEST_F(CliFaults, AnUnwritableOutFailsBeforeTheRun) {
  // --out below a regular file (root ignores permission bits, not ENOTDIR).
  const fs::path file = dir_ / "a-file";
  bfar::io::write_text_atomically(file, "x");
  // A sequence whose scan 3 is unreadable: failing on it would mean the run
  // started before --out was checked.
  const fs::path seq = copy_sequence("bad");
  fs::resize_file(scans_of(seq)[3], 100);
  const CliResult r = bfar(odometry(seq, file / "sub"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find((file / "sub").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot create the output folder"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CliFaults, AFullDiskFailsNamingTheFileAndKeepsEveryCompleteOutput) {
  const fs::path out = dir_ / "out";
  const fs::path run_dir = out / source_.filename();
  ASSERT_EQ(bfar(odometry(source_, out)).status, 0);
  const std::string old_metrics = slurp(run_dir / "metrics.json");
  // The trajectories (< 2.5 KB) fit below the limit, metrics.json does not.
  ASSERT_GT(old_metrics.size(), 5000u);
  ASSERT_LT(slurp(run_dir / "est_kitti.txt").size(), 3000u);
  // A file-size limit fails write(2) with EFBIG as a full disk fails it with
  // ENOSPC (SIGXFSZ ignored, as the kernel then returns the error).
  // popen's /bin/sh is dash here: ulimit -f counts 512-byte blocks, so 4 KiB.
  const CliResult r = bfar::test::run_command(
      "trap '' XFSZ; ulimit -f 8; exec " + std::string(BFAR_EXE) + " " + odometry(source_, out) +
      " --frames 12");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("metrics.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("too large"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  // Nothing half-written: the files written before the failure are the new
  // run's, complete; the one that failed is the old one, untouched.
  EXPECT_EQ(count_lines(slurp(run_dir / "est_tum.txt")), 12u);
  EXPECT_EQ(count_lines(slurp(run_dir / "est_kitti.txt")), 12u);
  EXPECT_EQ(slurp(run_dir / "metrics.json"), old_metrics);
  EXPECT_EQ(temporaries_in(out), 0u);
}

TEST_F(CliFaults, ASequenceStillBeingRecordedRunsUpToItsTruncatedLastScan) {
  // The recorder is writing the last file: half of it is on disk.
  const fs::path seq = copy_sequence("recording");
  const fs::path last = scans_of(seq).back();
  fs::resize_file(last, fs::file_size(last) / 2);
  const fs::path out = dir_ / "out";
  const CliResult strict = bfar(odometry(seq, out));
  EXPECT_EQ(strict.status, 1);
  EXPECT_NE(strict.err.find(last.filename().string()), std::string::npos) << strict.err;
  EXPECT_FALSE(fs::exists(out / "recording" / "est_tum.txt"));  // no partial output
  const CliResult skip = bfar(odometry(seq, out) + " --skip-bad --json");
  ASSERT_EQ(skip.status, 0) << skip.err;
  EXPECT_EQ(skip.json()["runs"][0]["frames"], kFrames - 1);
  EXPECT_EQ(count_lines(slurp(out / "recording" / "est_tum.txt")), kFrames - 1);
}

TEST_F(CliFaults, AMissingScanIsAGapTheOdometryBridges) {
  const fs::path seq = copy_sequence("gap");
  fs::remove(scans_of(seq)[7]);
  const CliResult info = bfar("info " + seq.string());
  EXPECT_NE(info.out.find("gap"), std::string::npos) << info.out << info.err;
  const fs::path out = dir_ / "out";
  const CliResult r = bfar(odometry(seq, out) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = r.json()["runs"][0];
  EXPECT_EQ(run["frames"], kFrames - 1);
  EXPECT_EQ(run["degenerate"], 0);  // the 0.5 s step is predicted and registered
  EXPECT_LT(run["rpe"]["trans_max_m"].get<double>(), 0.3) << run.dump();
}

TEST_F(CliFaults, AClockThatJumpsBackIsNamedOrSkipped) {
  // Scan 9's azimuths stamped by a clock set back: 0.4 s puts its sweep
  // before scan 8's, 3 s puts it far off its own file name.
  for (const std::int64_t back_us : {400'000, 3'000'000}) {
    SCOPED_TRACE(back_us);
    const fs::path seq = copy_sequence("jump" + std::to_string(back_us));
    const fs::path ninth = scans_of(seq)[9];
    bfar::ScanU8 scan = bfar::io::read_oxford_png(ninth);
    for (auto& t : scan.timestamps_us) t -= back_us;
    fs::remove(ninth);
    bfar::io::write_oxford_png(ninth, scan);
    const fs::path out = dir_ / ("out" + std::to_string(back_us));
    const CliResult strict = bfar(odometry(seq, out));
    EXPECT_EQ(strict.status, 1);
    EXPECT_NE(strict.err.find("scan 9 (" + ninth.string() + ")"), std::string::npos) << strict.err;
    EXPECT_EQ(count_lines(strict.err), 1u) << strict.err;
    EXPECT_FALSE(fs::exists(out / seq.filename() / "est_tum.txt"));  // nothing written
    const CliResult skip = bfar(odometry(seq, out) + " --skip-bad --json");
    ASSERT_EQ(skip.status, 0) << skip.err;
    const auto run = skip.json()["runs"][0];
    EXPECT_EQ(run["frames"], kFrames - 1);
    EXPECT_LT(run["rpe"]["trans_max_m"].get<double>(), 0.3) << run.dump();
  }
}

}  // namespace
