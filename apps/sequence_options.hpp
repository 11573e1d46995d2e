// The dataset sequence a command was pointed at, opened as its --format and
// --resolution say (bfar info, bfar show, bfar odometry).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "bfar/io/sequence.hpp"

namespace bfar::cli {

/// --format (auto: detected from the folder; npy, a file format, is refused)
/// and --resolution (nullopt: the dataset preset's). Throws ConfigError
/// naming --format.
io::SequenceOptions sequence_options(const std::string& format,
                                     std::optional<double> resolution = std::nullopt);

/// io::Sequence::open, its errors in the library's field names reported as
/// the options the user typed (--resolution, --format).
io::Sequence open_sequence(const std::filesystem::path& path, const io::SequenceOptions& options);

}  // namespace bfar::cli
