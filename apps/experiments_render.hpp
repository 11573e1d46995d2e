// `bfar experiments`: the analysis (experiments_analysis.hpp) rendered as
// the files experiments_report.hpp lists: CSV tables, figures and the
// Markdown report, and the text of numbers and cells they share.
//
// Errors: IoError naming a file that cannot be written, or (figures) when
// python3 with matplotlib is missing.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bfar/apps/experiments_analysis.hpp"
#include "bfar/apps/experiments_report.hpp"

namespace bfar::cli {

/// error_surface.csv, cfar_vs_pfa.csv, comparison.csv and crossval.csv in `out`.
void write_experiments_csvs(const ExperimentsAnalysis& analysis, const std::filesystem::path& out);

/// The PNG figures in `out`.
void write_experiments_figures(const ExperimentsAnalysis& analysis,
                               const std::filesystem::path& out);

/// The text of report.md; fills `summary` with its key lines.
std::string experiments_markdown(const ExperimentsAnalysis& analysis, ExperimentsSummary& summary);

// --- text shared by the renderers -------------------------------------------
/// `digits` significant digits; "–" when missing or not finite.
std::string num(const std::optional<double>& v, int digits = 3);
/// Exact (number_text), empty when missing.
std::string csv_num(const std::optional<double>& v);
/// A probability in 3 significant digits (2 below 0.01).
std::string pfa_text(double p);
/// "a=1 b=20 pfa_ub=..." (no commas, for CSV fields).
std::string cell_csv(const ExperimentsAnalysis& analysis, const eval::GridPoint& p);
/// "a = 1, b = 20 (Pfa_ub 9.5e-07)".
std::string cell_text(const ExperimentsAnalysis& analysis, const eval::GridPoint& p);
/// The sequences' names, comma-separated.
std::string names(const ExperimentsAnalysis& analysis, const std::vector<std::size_t>& seqs);

}  // namespace bfar::cli
