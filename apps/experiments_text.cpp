#include <cmath>
#include <cstdio>
#include <sstream>

#include "bfar/apps/experiments_render.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {

std::string num(const std::optional<double>& v, int digits) {
  if (!v || !std::isfinite(*v)) return "–";
  std::ostringstream s;
  s.precision(digits);
  s << *v;
  return s.str();
}

std::string csv_num(const std::optional<double>& v) { return v ? number_text(*v) : ""; }

std::string pfa_text(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, p >= 0.01 ? "%.3g" : "%.2g", p);
  return buffer;
}

std::string cell_csv(const ExperimentsAnalysis& analysis, const eval::GridPoint& p) {
  return "a=" + number_text(p.a) + " b=" + number_text(p.b) + " pfa_ub=" +
         number_text(analysis.pfa_ub(p.a));
}

std::string cell_text(const ExperimentsAnalysis& analysis, const eval::GridPoint& p) {
  return "a = " + number_text(p.a) + ", b = " + number_text(p.b) + " (Pfa_ub " +
         pfa_text(analysis.pfa_ub(p.a)) + ")";
}

std::string names(const ExperimentsAnalysis& analysis, const std::vector<std::size_t>& seqs) {
  std::string text;
  for (std::size_t s : seqs)
    text += (text.empty() ? "" : ", ") + analysis.data().sequences[s].name;
  return text;
}

}  // namespace bfar::cli
