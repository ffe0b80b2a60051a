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

plot::Series::Style style_of(const xml::PlotSpec& p) {
  if (p.style == "points") return plot::Series::Style::Points;
  if (p.style == "linepoints") return plot::Series::Style::LinePoints;
  return plot::Series::Style::Line;
}

plot::Figure figure_for(const xml::PlotSpec& p, const RunReport& first) {
  plot::Figure f;
  f.title = p.title.empty() ? p.name : p.title;
  f.x_label = p.x_label.empty() ? label(first, p.x) : p.x_label;
  f.y_label = p.y_label.empty() ? (p.y.size() == 1 ? label(first, p.y[0]) : std::string()) : p.y_label;
  f.equal_aspect = p.equal_aspect;
  for (const auto& e : p.hline_exprs) f.horizontal_lines.push_back(evaluate_constant_expression(e, first.parameters));
  for (const auto& e : p.vline_exprs) f.vertical_lines.push_back(evaluate_constant_expression(e, first.parameters));
  return f;
}

// Renders to "<dir>/<name>.partial.*" and stages each file over "<dir>/<name>.*".
std::vector<std::string> write_staged_figure(const plot::Figure& f, const std::string& dir, const std::string& name,
                                             std::vector<std::string>& warnings, OutputSet& staged) {
  const std::string final_prefix = dir + "/" + name, staged_prefix = final_prefix + ".partial";
  for (const char* ext : {".svg", ".png"}) check_replaceable(final_prefix + ext);
  auto r = plot::write_figure(f, staged_prefix);
  std::vector<std::string> files;
  for (const auto& file : r.files) {
    const std::string ext = file.substr(staged_prefix.size());
    staged.add_staged(file, final_prefix + ext, true);
    files.push_back(final_prefix + ext);
  }
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  return files;
}

}  // namespace

void check_plots(const xml::ModelSpec& spec, const RunReport& built) {
  for (const auto& p : spec.plots) {
    column(built, p.x, p);
    for (const auto& y : p.y) column(built, y, p);
    for (const auto* exprs : {&p.hline_exprs, &p.vline_exprs})
      for (const auto& e : *exprs) {
        try {
          evaluate_constant_expression(e, built.parameters);
        } catch (const std::exception& ex) {
          throw ModelError(p.where, "plot '" + p.name + "': reference line '" + e + "': " + ex.what());
        }
      }
  }
}

std::vector<std::string> write_run_plots(const xml::ModelSpec& spec, const RunReport& run, const std::string& dir,
                                         std::vector<std::string>& warnings, OutputSet& staged) {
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
    const auto written = write_staged_figure(f, dir, p.name, warnings, staged);
    files.insert(files.end(), written.begin(), written.end());
  }
  return files;
}

std::vector<std::string> write_overlay_plots(const xml::ModelSpec& spec, const std::vector<RunReport>& runs,
                                             const std::string& dir, std::vector<std::string>& warnings,
                                             OutputSet& staged) {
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
    const auto written = write_staged_figure(f, dir, p.name, warnings, staged);
    files.insert(files.end(), written.begin(), written.end());
  }
  return files;
}

}  // namespace drillbond::app
