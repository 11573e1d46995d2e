#include "bfar/apps/sequence_options.hpp"

#include "bfar/apps/cli_errors.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {

io::SequenceOptions sequence_options(const std::string& format, std::optional<double> resolution) {
  io::SequenceOptions options;
  options.resolution_m = resolution;
  if (format == "auto") return options;
  if (format == "npy")
    throw ConfigError("--format", format,
                      "a sequence folder is oxford, boreas, mulran or radiate (npy is a file)");
  options.format = with_option("--format", [&] { return io::parse_dataset_format(format); });
  return options;
}

io::Sequence open_sequence(const std::filesystem::path& path, const io::SequenceOptions& options) {
  return with_options(FieldOptions{{"resolution_m", "--resolution"}, {"format", "--format"}},
                      [&] { return io::Sequence::open(path, options); });
}

}  // namespace bfar::cli
