#include "app/plots.h"

#include <algorithm>

#include "graph/law.h"
#include "plot/figure.h"

namespace drillbond::app {

namespace {

const std::vector<double>& column(const RunReport& run, const std::string& name, const xml::PlotSpec& p) {
  const auto it = std::find(run.header.begin(), run.header.end(), name);
  if (it == run.header.end())
    throw ModelError(p.where, "plot '" + p.name + "': no probe named '" + name + "'");
  return run.columns[static_cast<std::size_t>(it - run.header.begin())];
}

std::string label(const RunReport& run, const std::string& name) {
  const auto it = std::find(run.header.begin(), run.header.end(), name);
  if (it == run.header.end()) return name;
  const auto& unit = run.units[static_cast<std::size_t>(it - run.header.begin())];
  return unit.empty() ? name : name + " [" + unit + "]";
}

// The y label for several series: "F1, F2 [N]" when they share a unit, else each with its own.
std::string joined_label(const RunReport& run, const std::vector<std::string>& names) {
  std::vector<std::string> units;
  for (const auto& n : names) {
    const auto it = std::find(run.header.begin(), run.header.end(), n);
    units.push_back(it == run.header.end() ? std::string() : run.units[static_cast<std::size_t>(it - run.header.begin())]);
  }
  const bool shared = std::all_of(units.begin(), units.end(), [&](const std::string& u) { return u == units.front(); });
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + (shared ? n : label(run, n));
  return shared && !units.front().empty() ? s + " [" + units.front() + "]" : s;
}

plot::Series::Style style_of(const xml::PlotSpec& p) {
  if (p.style == "points") return plot::Series::Style::Points;
  if (p.style == "linepoints") return plot::Series::Style::LinePoints;
  return plot::Series::Style::Line;
}

plot::Figure figure_for(const xml::PlotSpec& p, const RunReport& first) {
  plot::Figure f;
  f.title = p.title.empty() ? p.name : p.title;
  f.x_label = p.x_label.empty() ? label(first, p.x) : p.x_label;
  f.y_label = p.y_label.empty() ? joined_label(first, p.y) : p.y_label;
  f.equal_aspect = p.equal_aspect;
  for (const auto& e : p.hline_exprs) f.horizontal_lines.push_back(evaluate_constant_expression(e, first.parameters));
  for (const auto& e : p.vline_exprs) f.vertical_lines.push_back(evaluate_constant_expression(e, first.parameters));
  return f;
}

}  // namespace

std::vector<std::string> write_run_plots(const xml::ModelSpec& spec, const RunReport& run, const std::string& dir,
                                         std::vector<std::string>& warnings) {
  std::vector<std::string> files;
  for (const auto& p : spec.plots) {
    if (p.cases == "all") continue;
    if (!p.cases.empty() && p.cases != run.case_name) continue;
    auto f = figure_for(p, run);
    if (!run.case_name.empty()) f.title += " (" + run.case_name + ")";
    for (const auto& y : p.y) {
      plot::Series s;
      s.label = y;
      s.style = style_of(p);
      s.x = column(run, p.x, p);
      s.y = column(run, y, p);
      f.series.push_back(std::move(s));
    }
    auto r = plot::write_figure(f, dir + "/" + p.name);
    files.insert(files.end(), r.files.begin(), r.files.end());
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  }
  return files;
}

std::vector<std::string> write_overlay_plots(const xml::ModelSpec& spec, const std::vector<RunReport>& runs,
                                             const std::string& dir, std::vector<std::string>& warnings) {
  std::vector<std::string> files;
  if (runs.empty()) return files;
  for (const auto& p : spec.plots) {
    if (p.cases != "all") continue;
    auto f = figure_for(p, runs.front());
    for (const auto& run : runs)
      for (const auto& y : p.y) {
        plot::Series s;
        s.label = p.y.size() == 1 ? run.case_name : run.case_name + ": " + y;
        s.style = style_of(p);
        s.x = column(run, p.x, p);
        s.y = column(run, y, p);
        f.series.push_back(std::move(s));
      }
    auto r = plot::write_figure(f, dir + "/" + p.name);
    files.insert(files.end(), r.files.begin(), r.files.end());
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  }
  return files;
}

}  // namespace drillbond::app
