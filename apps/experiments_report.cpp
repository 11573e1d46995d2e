// The outputs in order: the CSVs first (they survive a missing matplotlib),
// then the figures, then report.md. What the numbers are is
// experiments_analysis.hpp; how each file looks is experiments_render.hpp.
#include "bfar/apps/experiments_report.hpp"

#include "bfar/apps/experiments_analysis.hpp"
#include "bfar/apps/experiments_render.hpp"
#include "bfar/io/atomic_file.hpp"

namespace bfar::cli {

ExperimentsSummary write_experiments_report(const ExperimentsData& data,
                                            const std::filesystem::path& out) {
  const ExperimentsAnalysis analysis(data);
  write_experiments_csvs(analysis, out);
  if (data.config.plots) write_experiments_figures(analysis, out);
  ExperimentsSummary summary;
  io::write_text_atomically(out / "report.md", experiments_markdown(analysis, summary));
  return summary;
}

}  // namespace bfar::cli
