// The fingerprint of a grid job: everything besides (a, b) that affects its
// result, so a resumed grid reuses a stored row only when it would compute
// the same numbers again.
//
// The canonical text lists, as "key=value" lines with numbers in their
// shortest round-trip form:
//   * a format version (kGridFingerprintVersion, bumped when the meaning of a
//     stored metric changes);
//   * every field of the odometry config (odometry/config.hpp) except the
//     backend name, which never changes a result (every backend is
// bit-identical on uint8 scans, docs/architecture.md, *The exactness contract*);
//   * every field of the cell's detector except scale and offset (the key);
//   * the evaluation settings (segment lengths, step, association, RPE delta);
//   * the sequence: folder name, dataset preset (name, resolution, range
//     offset, sweep, azimuths, bins), the scans run [0, end), their first and
//     last stamps and the number of ground-truth pairs. The scan pixels are not
//     hashed (that would mean reading the whole sequence): a sequence rewritten
//     in place with other content and the same stamps is not detected.
// fingerprint_of hashes it with 64-bit FNV-1a into 16 lower-case hex digits.
// A new field added to OdometryConfig or DetectorConfig must be added to
// fingerprint_text (fingerprint.cpp) too.
//
// Pure functions, thread-safe; they allocate the returned strings.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "bfar/eval/evaluation.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/core/detector_config.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::eval {

inline constexpr int kGridFingerprintVersion = 1;

/// The canonical text described above. `odometry.features.detector` is ignored: the
/// job's detector is `detector` (whose scale and offset are ignored too).
std::string fingerprint_text(const odometry::OdometryConfig& odometry,
                             const DetectorConfig& detector, const EvaluationConfig& evaluation,
                             const io::Sequence& sequence, std::size_t end);

/// 64-bit FNV-1a of `text` as 16 hex digits.
std::string fingerprint_of(std::string_view text);

}  // namespace bfar::eval
