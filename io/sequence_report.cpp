#include "bfar/io/sequence_report.hpp"

#include <string>

#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

// The first azimuth whose stamp is earlier than the one before, if any.
std::optional<std::size_t> first_decreasing_stamp(const ScanU8& scan) {
  for (std::size_t a = 1; a < scan.timestamps_us.size(); ++a)
    if (scan.timestamps_us[a] < scan.timestamps_us[a - 1]) return a;
  return std::nullopt;
}

}  // namespace

SequenceReport make_report(const Sequence& sequence, const ReportOptions& options) {
  SequenceReport r;
  r.path = sequence.root();
  r.format = sequence.format();
  r.preset = sequence.preset().name;
  r.scans = sequence.size();
  r.resolution_m = sequence.preset().resolution_m;
  r.range_offset_m = sequence.preset().range_offset_m;
  r.blind_range_m = sequence.preset().blind_range_m;
  r.stamp_instant = sequence.preset().stamp_instant;
  r.duration_s = sequence.duration_s();
  r.has_ground_truth = sequence.has_ground_truth();
  r.gt_pairs_matched = sequence.gt_pairs_matched();
  r.has_gps = sequence.layout().has_gps;
  r.problems = sequence.problems();

  if (!options.verify) {
    try {
      const SequenceScan first = sequence.read(0);
      r.azimuths = first.scan.azimuths;
      r.bins = first.scan.bins;
    } catch (const IoError& e) {
      r.problems.push_back(std::string("the first scan cannot be decoded: ") + e.what());
    }
    return r;
  }

  r.verified = true;
  ReadAheadOptions read;
  read.depth = options.read_ahead;
  read.skip_bad = true;
  read.require_uniform_shape = true;
  ReadAhead scans(sequence, read);
  std::size_t decreasing = 0;
  while (const auto s = scans.next()) {
    if (r.scans_decoded++ == 0) {
      r.azimuths = s->scan.azimuths;
      r.bins = s->scan.bins;
    }
    if (const auto a = first_decreasing_stamp(s->scan)) {
      if (decreasing++ < options.max_listed)
        r.problems.push_back(s->path.string() + ": non-monotonic azimuth stamps (azimuth " +
                             std::to_string(*a) + " at " +
                             std::to_string(s->scan.timestamps_us[*a]) + " us, before it " +
                             std::to_string(s->scan.timestamps_us[*a - 1]) + " us)");
    }
  }
  if (decreasing > options.max_listed)
    r.problems.push_back("... and " + std::to_string(decreasing - options.max_listed) +
                         " more scans with non-monotonic azimuth stamps");
  r.bad_scans = scans.skipped();
  for (const SkippedScan& bad : r.bad_scans) r.problems.push_back("bad scan: " + bad.reason);
  return r;
}

}  // namespace bfar::io
