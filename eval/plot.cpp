#include "bfar/eval/plot.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "bfar/eval/plot_process.hpp"
#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

nlohmann::json labels_json(const PlotLabels& labels, const char* x_default,
                           const char* y_default) {
  return {{"title", labels.title},
          {"x_label", labels.x_label.empty() ? x_default : labels.x_label},
          {"y_label", labels.y_label.empty() ? y_default : labels.y_label}};
}

/// Finite values, strictly increasing, positive on a log axis.
void check_axis(std::span<const double> values, bool log, const char* what) {
  const std::string name(what);
  if (values.empty()) throw InputError(name + ": no values");
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw InputError(name + "[" + std::to_string(i) + "] = " + number_text(values[i]) +
                       " is not finite");
    if (log && values[i] <= 0.0)
      throw InputError(name + "[" + std::to_string(i) + "] = " + number_text(values[i]) +
                       " cannot be shown on a log axis");
    if (i > 0 && values[i] <= values[i - 1])
      throw InputError(name + " must be strictly increasing (" + number_text(values[i - 1]) +
                       " then " + number_text(values[i]) + ")");
  }
}

const char* best_name(BestCell best) {
  switch (best) {
    case BestCell::lowest: return "lowest";
    case BestCell::highest: return "highest";
    case BestCell::none: return "none";
  }
  return "none";
}

}  // namespace

PlotSeries trajectory_series(std::string name, std::span<const io::Pose2> poses, std::string color,
                             bool dashed) {
  PlotSeries s;
  s.name = std::move(name);
  s.color = std::move(color);
  s.dashed = dashed;
  s.x.reserve(poses.size());
  s.y.reserve(poses.size());
  for (const io::Pose2& p : poses) {
    s.x.push_back(p.x);
    s.y.push_back(p.y);
  }
  return s;
}

void plot_trajectories(const std::filesystem::path& target, const std::vector<PlotSeries>& series,
                       const PlotLabels& labels) {
  if (series.empty()) throw InputError("plot_trajectories: no series");
  nlohmann::json data = labels_json(labels, "x [m]", "y [m]");
  data["series"] = nlohmann::json::array();
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    const std::string who = "plot_trajectories: series " + std::to_string(k) + " (" + s.name + ")";
    if (s.x.size() != s.y.size())
      throw InputError(who + " has " + std::to_string(s.x.size()) + " x and " +
                       std::to_string(s.y.size()) + " y values");
    if (s.x.empty()) throw InputError(who + " has no points");
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        throw InputError(who + ": point " + std::to_string(i) + " is not finite");
    data["series"].push_back({{"name", s.name},
                              {"x", s.x},
                              {"y", s.y},
                              {"color", s.color},
                              {"dashed", s.dashed},
                              {"markers", s.markers}});
  }
  detail::render_plot(target, "trajectories", data);
}

void plot_heatmap(const std::filesystem::path& target, std::span<const double> x,
                  std::span<const double> y, std::span<const double> z,
                  const HeatmapOptions& options) {
  check_axis(x, options.log_x, "plot_heatmap: x");
  check_axis(y, options.log_y, "plot_heatmap: y");
  if (z.size() != x.size() * y.size())
    throw InputError("plot_heatmap: z has " + std::to_string(z.size()) + " values for " +
                     std::to_string(y.size()) + " x " + std::to_string(x.size()) + " cells");
  for (std::size_t i = 0; i < z.size(); ++i)
    if (std::isinf(z[i]))
      throw InputError("plot_heatmap: z[" + std::to_string(i) + "] is infinite (NaN marks a "
                       "cell without a value)");
  nlohmann::json data = labels_json(options.labels, "x", "y");
  data["x"] = std::vector<double>(x.begin(), x.end());
  data["y"] = std::vector<double>(y.begin(), y.end());
  data["z"] = std::vector<double>(z.begin(), z.end());  // NaN becomes null
  data["log_x"] = options.log_x;
  data["log_y"] = options.log_y;
  data["best"] = best_name(options.best);
  data["annotate"] = options.annotate;
  data["colorbar_label"] = options.colorbar_label;
  data["colormap"] = options.colormap.empty() ? "viridis" : options.colormap;
  detail::render_plot(target, "heatmap", data);
}

void plot_lines(const std::filesystem::path& target, std::span<const double> x,
                const std::vector<NamedValues>& lines, const PlotLabels& labels, bool log_x,
                bool log_y) {
  if (lines.empty()) throw InputError("plot_lines: no lines");
  if (x.empty()) throw InputError("plot_lines: no x values");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]))
      throw InputError("plot_lines: x[" + std::to_string(i) + "] is not finite");
    if (log_x && x[i] <= 0.0)
      throw InputError("plot_lines: x[" + std::to_string(i) + "] = " + number_text(x[i]) +
                       " cannot be shown on a log axis");
  }
  nlohmann::json data = labels_json(labels, "x", "y");
  data["x"] = std::vector<double>(x.begin(), x.end());
  data["log_x"] = log_x;
  data["log_y"] = log_y;
  data["series"] = nlohmann::json::array();
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const NamedValues& l = lines[k];
    if (l.y.size() != x.size())
      throw InputError("plot_lines: line " + std::to_string(k) + " (" + l.name + ") has " +
                       std::to_string(l.y.size()) + " values for " + std::to_string(x.size()) +
                       " x values");
    for (std::size_t i = 0; i < l.y.size(); ++i)
      if (std::isinf(l.y[i]))
        throw InputError("plot_lines: line " + std::to_string(k) + " (" + l.name +
                         ") value " + std::to_string(i) + " is infinite");
    data["series"].push_back({{"name", l.name}, {"y", l.y}});
  }
  detail::render_plot(target, "lines", data);
}

}  // namespace bfar::eval
