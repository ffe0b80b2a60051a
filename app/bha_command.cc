// drillbond bha MODEL -o DIR: the BHA analyses of a Bha component (docs/cli.md, "bha"): modes with
// critical speeds and shapes, forced response over an rpm range with the rpm window, the static
// solution in the inclined hole, and optionally the modes over a WOB range tracked by MAC.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include "app/commands.h"
#include "app/output.h"
#include "components/bha.h"
#include "components/bha_analysis.h"
#include "plot/figure.h"
#include "xml/component_children.h"

namespace drillbond::app {

namespace {

struct BhaOptions {
  std::string model, out, component;
  std::vector<std::string> sets;
  std::string rpm = "20:250:231", wob;
  double side_force_limit = 0, stress_limit = 0;
  std::size_t mode_count = 0;
  bool plots = true;
};

struct BhaRange {
  double from = 0, to = 0;
  std::size_t count = 0;
};

BhaRange parse_bha_range(const std::string& text, const std::string& option) {
  BhaRange r;
  char c1 = 0, c2 = 0;
  double n = 0;
  std::istringstream is(text);
  if (!(is >> r.from >> c1 >> r.to >> c2 >> n) || c1 != ':' || c2 != ':' || !(n >= 1) || n != std::floor(n) ||
      n > 100000 || !std::isfinite(r.from) || !std::isfinite(r.to) || !is.eof())
    throw CLI::ValidationError(option, "expected FROM:TO:COUNT (COUNT a whole number 1..100000), got '" + text + "'");
  r.count = static_cast<std::size_t>(n);
  return r;
}

std::string bha_number(double v) { return format_double(v); }

const components::Bha& find_bha(const xml::ModelSpec& spec, const std::string& wanted,
                                std::unique_ptr<components::Component>& holder,
                                const std::map<std::string, double>& overrides) {
  std::string id = wanted;
  if (id.empty())
    for (const auto& c : spec.components)
      if (c.type == "Bha") {
        id = c.id;
        break;
      }
  if (id.empty()) throw ModelError(SourceLocation{spec.file, 0}, "the model has no component of type Bha");
  holder = xml::build_component(spec, id, overrides);
  const auto* bha = dynamic_cast<const components::Bha*>(holder.get());
  if (!bha) throw ModelError(SourceLocation{spec.file, 0}, "component '" + id + "' is not a Bha");
  return *bha;
}

std::vector<double> stabilizer_positions(const components::Bha& bha) {
  std::vector<double> s;
  for (const auto& st : bha.layout().stabilizers) s.push_back(st.position);
  return s;
}

int run_bha(const BhaOptions& o) {
  const xml::ModelSpec spec = xml::parse_file(o.model);
  const auto overrides = parse_sets(o.sets, spec);
  std::unique_ptr<components::Component> holder;
  const components::Bha& bha = find_bha(spec, o.component, holder, overrides);
  const BhaRange rpm = parse_bha_range(o.rpm, "--rpm");
  if (!(rpm.from >= 0 && rpm.to > rpm.from))
    throw CLI::ValidationError("--rpm", "needs 0 <= FROM < TO, got '" + o.rpm + "'");
  const std::size_t n_modes = o.mode_count ? std::min(o.mode_count, bha.beam().size()) : bha.modes();
  const auto& lay = bha.layout();

  // Everything is computed before anything is written: a failure leaves the previous results.
  const auto shapes = components::bha_mode_shapes(bha, n_modes);
  const auto response = components::bha_forced_response(bha, rpm.from, rpm.to, rpm.count);
  const auto bands = components::rpm_window(response, o.side_force_limit, o.stress_limit);
  std::optional<components::BhaStatic> statics;
  std::string static_note;
  try {
    statics = components::bha_static(bha);
  } catch (const std::runtime_error& e) {
    static_note = e.what();
  }

  create_output_folder(o.out);
  OutputFolderLock lock(o.out);
  OutputSet files;
  std::ostringstream modes_csv;
  modes_csv << "mode,frequency_hz,critical_rpm,critical_rpm_bit,participation\n";
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const double f = shapes[k].frequency_hz;
    modes_csv << k + 1 << "," << bha_number(f) << "," << bha_number(60 * f) << ","
              << (bha.bit_force() > 0 ? bha_number(60 * f / bha.bit_force_order()) : std::string()) << ","
              << bha_number(shapes[k].participation) << "\n";
  }
  files.stage_text(o.out + "/modes.csv", modes_csv.str());
  const auto& nodes = bha.beam().nodes();
  std::ostringstream shapes_csv;
  shapes_csv << "s_m";
  for (std::size_t k = 0; k < shapes.size(); ++k) shapes_csv << ",mode" << k + 1;
  for (std::size_t k = 0; k < shapes.size(); ++k) shapes_csv << ",mode" << k + 1 << "_moment_n_m";
  shapes_csv << "\n";
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    shapes_csv << bha_number(nodes[i]);
    for (const auto& m : shapes) shapes_csv << "," << bha_number(m.deflection[i]);
    for (const auto& m : shapes) shapes_csv << "," << bha_number(m.moment[i]);
    shapes_csv << "\n";
  }
  files.stage_text(o.out + "/mode_shapes.csv", shapes_csv.str());

  std::ostringstream fr;
  fr << "rpm,max_deflection_m,at_m,clearance_ratio,max_moment_n_m,max_stress_pa";
  for (const auto& s : response.supports) fr << "," << s << "_side_force_n";
  fr << "\n";
  std::vector<double> ratio(response.rpm.size(), 0.0), envelope(nodes.size(), 0.0), moment_env(nodes.size(), 0.0);
  for (std::size_t k = 0; k < response.rpm.size(); ++k) {
    std::size_t at = 0;
    double mmax = 0, smax = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (response.deflection[k][i] > response.deflection[k][at]) at = i;
      if (std::isfinite(response.clearance[i]) && response.clearance[i] > 0)
        ratio[k] = std::max(ratio[k], response.deflection[k][i] / response.clearance[i]);
      mmax = std::max(mmax, response.moment[k][i]);
      smax = std::max(smax, response.stress[k][i]);
      envelope[i] = std::max(envelope[i], response.deflection[k][i]);
      moment_env[i] = std::max(moment_env[i], response.moment[k][i]);
    }
    fr << bha_number(response.rpm[k]) << "," << bha_number(response.deflection[k][at]) << "," << bha_number(nodes[at])
       << "," << bha_number(ratio[k]) << "," << bha_number(mmax) << "," << bha_number(smax);
    for (double f : response.side_force[k]) fr << "," << bha_number(f);
    fr << "\n";
  }
  files.stage_text(o.out + "/forced_response.csv", fr.str());
  std::ostringstream env;
  env << "s_m,clearance_m,deflection_envelope_m,moment_envelope_n_m\n";
  for (std::size_t i = 0; i < nodes.size(); ++i)
    env << bha_number(nodes[i]) << "," << bha_number(response.clearance[i]) << "," << bha_number(envelope[i]) << ","
        << bha_number(moment_env[i]) << "\n";
  files.stage_text(o.out + "/envelope.csv", env.str());
  std::ostringstream win;
  win << "from_rpm,to_rpm,safe,reason\n";
  for (const auto& b : bands)
    win << bha_number(b.from) << "," << bha_number(b.to) << "," << (b.safe ? 1 : 0) << ",\"" << b.reason << "\"\n";
  files.stage_text(o.out + "/rpm_window.csv", win.str());
  if (statics) {
    std::ostringstream st;
    st << "name,position_m,side_force_n,wall,to_m\n";
    for (const auto& r : statics->reactions)
      st << r.name << "," << bha_number(r.position) << "," << bha_number(r.side_force) << "," << r.wall << ","
         << bha_number(r.to) << "\n";
    files.stage_text(o.out + "/static.csv", st.str());
    std::ostringstream pr;
    pr << "s_m,deflection_m,slope_rad,moment_n_m,shear_n,axial_force_n,clearance_m,deflection_y_m\n";
    for (std::size_t i = 0; i < statics->nodes.size(); ++i)
      pr << bha_number(statics->nodes[i]) << "," << bha_number(statics->deflection[i]) << ","
         << bha_number(statics->slope[i]) << "," << bha_number(statics->moment[i]) << ","
         << bha_number(statics->shear[i]) << "," << bha_number(statics->axial_force[i]) << ","
         << bha_number(statics->clearance[i]) << "," << bha_number(statics->deflection_y[i]) << "\n";
    files.stage_text(o.out + "/static_profile.csv", pr.str());
  }
  // Modes over a WOB range, numbered by shape (MAC against the previous WOB point).
  if (!o.wob.empty()) {
    const BhaRange wob = parse_bha_range(o.wob, "--wob");
    std::ostringstream sw;
    sw << "wob_n";
    for (std::size_t k = 0; k < n_modes; ++k) sw << ",mode" << k + 1 << "_hz";
    sw << "\n";
    std::vector<Eigen::VectorXcd> previous;
    std::string wob_name;
    for (const auto& c : spec.components)
      if (c.id == bha.id() && c.parameters.count("wob")) wob_name = c.parameters.at("wob").value;
    for (std::size_t k = 0; k < wob.count; ++k) {
      const double w = wob.count == 1 ? wob.from : wob.from + (wob.to - wob.from) * k / (wob.count - 1.0);
      auto point_overrides = overrides;
      if (wob_name.empty() || !std::count_if(spec.parameters.begin(), spec.parameters.end(),
                                             [&](const auto& p) { return p.name == wob_name; }))
        throw CLI::ValidationError("--wob", "the Bha's wob attribute must name a <parameter> to sweep it");
      point_overrides[wob_name] = w;
      std::unique_ptr<components::Component> h;
      const auto& b = find_bha(spec, bha.id(), h, point_overrides);
      // The Bha's analyses' modes at this WOB (with the torque, if set: twisted shapes, complex MAC).
      const auto point_shapes = components::bha_mode_shapes(b, n_modes);
      std::vector<Eigen::VectorXcd> current;
      for (const auto& m : point_shapes) current.push_back(m.vector);
      std::vector<double> f(n_modes, std::numeric_limits<double>::quiet_NaN());
      const auto map = previous.empty() ? std::vector<std::size_t>()
                                        : components::track_modes(previous, current, b.beam().mass_matrix());
      std::vector<Eigen::VectorXcd> ordered(n_modes);
      for (std::size_t m = 0; m < current.size(); ++m) {
        const std::size_t slot = map.empty() ? m : map[m];
        if (slot < n_modes) {
          f[slot] = point_shapes[m].frequency_hz;
          ordered[slot] = current[m];
        }
      }
      for (std::size_t m = 0; m < n_modes; ++m)
        if (ordered[m].size() == 0) ordered[m] = previous.empty() ? current[m] : previous[m];
      previous = ordered;
      sw << bha_number(w);
      for (double x : f) sw << "," << bha_number(x);
      sw << "\n";
    }
    files.stage_text(o.out + "/modes_vs_wob.csv", sw.str());
  }
  files.commit();

  std::vector<std::string> warnings;
  if (o.plots) {
    const auto stabs = stabilizer_positions(bha);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      plot::Figure fig;
      fig.title = bha.id() + " mode " + std::to_string(k + 1) + ": " +
                  bha_number(std::round(shapes[k].frequency_hz * 1000) / 1000) + " Hz, critical " +
                  bha_number(std::round(60 * shapes[k].frequency_hz * 10) / 10) + " rpm";
      fig.x_label = "distance from the bit [m] (dashed: stabilizers)";
      fig.y_label = "lateral deflection (max 1), both planes";
      fig.series.push_back({"mode " + std::to_string(k + 1), nodes, shapes[k].deflection});
      fig.vertical_lines = stabs;
      fig.horizontal_lines = {0.0};
      for (const auto& w : plot::write_figure(fig, o.out + "/mode" + std::to_string(k + 1)).warnings)
        warnings.push_back(w);
    }
    plot::Figure env_fig;
    env_fig.title =
        bha.id() + ": whirl radius envelope over " + bha_number(rpm.from) + "-" + bha_number(rpm.to) + " rpm";
    env_fig.x_label = "distance from the bit [m] (dashed: stabilizers)";
    env_fig.y_label = "radius [mm]";
    std::vector<double> mm, cplus, cminus, xs;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!std::isfinite(response.clearance[i])) continue;
      xs.push_back(nodes[i]);
      mm.push_back(1e3 * envelope[i]);
      cplus.push_back(1e3 * response.clearance[i]);
      cminus.push_back(-1e3 * response.clearance[i]);
    }
    if (xs.empty())
      for (std::size_t i = 0; i < nodes.size(); ++i) xs.push_back(nodes[i]), mm.push_back(1e3 * envelope[i]);
    env_fig.series.push_back({"deflection envelope", xs, mm});
    if (!cplus.empty()) {
      env_fig.series.push_back({"+ clearance", xs, cplus});
      env_fig.series.push_back({"- clearance", xs, cminus});
    }
    env_fig.vertical_lines = stabs;
    for (const auto& w : plot::write_figure(env_fig, o.out + "/envelope").warnings) warnings.push_back(w);
    plot::Figure win_fig;
    win_fig.title = bha.id() + ": rpm window (deflection / clearance; 1 = wall contact; dashed: critical speeds)";
    win_fig.x_label = "rotary speed [rpm]";
    win_fig.y_label = "max deflection / clearance";
    win_fig.series.push_back({"unbalance response", response.rpm, ratio});
    win_fig.horizontal_lines = {1.0};
    for (const auto& m : shapes)
      if (60 * m.frequency_hz >= rpm.from && 60 * m.frequency_hz <= rpm.to)
        win_fig.vertical_lines.push_back(60 * m.frequency_hz);
    for (const auto& w : plot::write_figure(win_fig, o.out + "/rpm_window").warnings) warnings.push_back(w);
    if (statics) {
      plot::Figure sf;
      sf.title = bha.id() + ": static deflection in the hole (" +
                 bha_number(std::round(bha.loads().inclination * 1800 / components::kPi) / 10) + " deg)";
      sf.x_label = "distance from the bit [m] (dashed: stabilizers)";
      sf.y_label = "deflection toward the high side [mm]";
      std::vector<double> d, cp, cm;
      for (std::size_t i = 0; i < statics->nodes.size(); ++i) {
        d.push_back(1e3 * statics->deflection[i]);
        cp.push_back(1e3 * statics->clearance[i]);
        cm.push_back(-1e3 * statics->clearance[i]);
      }
      sf.series.push_back({"deflection", statics->nodes, d});
      sf.series.push_back({"high-side wall", statics->nodes, cp});
      sf.series.push_back({"low-side wall", statics->nodes, cm});
      sf.vertical_lines = stabs;
      for (const auto& w : plot::write_figure(sf, o.out + "/static").warnings) warnings.push_back(w);
    }
  }

  std::printf("%s: %zu items over %.3f m, %zu elements; hole %.4f m\n", bha.id().c_str(),
              lay.sections.size() + lay.stabilizers.size() + lay.masses.size(), lay.length(),
              bha.beam().element_count(), lay.hole_diameter);
  std::printf(" mode  frequency [Hz]  critical speed [rpm]  (each mode is an x/y pair)\n");
  for (std::size_t k = 0; k < shapes.size(); ++k)
    std::printf("%5zu  %14.4f  %20.1f\n", k + 1, shapes[k].frequency_hz, 60 * shapes[k].frequency_hz);
  std::printf("rpm window (%g-%g rpm):\n", rpm.from, rpm.to);
  for (const auto& b : bands)
    std::printf("  %8.1f - %8.1f rpm  %s%s%s\n", b.from, b.to, b.safe ? "safe" : "avoid", b.safe ? "" : ": ",
                b.reason.c_str());
  if (statics) {
    std::printf("static side forces (bit tilt %.4g rad):\n", statics->bit_tilt);
    for (const auto& r : statics->reactions)
      std::printf("  %-12s at %8.3f m  %10.1f N  %s\n", r.name.c_str(), r.position, r.side_force, r.wall.c_str());
  } else {
    std::printf("static solution not computed: %s\n", static_note.c_str());
  }
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return kOk;
}

}  // namespace

void add_bha_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BhaOptions>();
  auto* cmd = app.add_subcommand(
      "bha",
      "BHA analyses of a Bha component: modes and critical speeds, mode shapes, unbalance forced response and "
      "rpm window, static side forces in the inclined hole (CSV and plots in --out)");
  cmd->add_option("model", o->model, "model file")->required();
  cmd->add_option("-o,--out", o->out, "output folder")->required();
  cmd->add_option("--component", o->component, "the Bha's id (default: the first Bha in the model)");
  cmd->add_option("--set", o->sets, "NAME=VALUE parameter override (repeatable)");
  cmd->add_option("--rpm", o->rpm, "rotary speed range FROM:TO:COUNT for the forced response [rpm]")
      ->capture_default_str();
  cmd->add_option("--side-force-limit", o->side_force_limit, "rpm window: support side force limit [N] (0 = none)");
  cmd->add_option("--stress-limit", o->stress_limit, "rpm window: bending stress limit [Pa] (0 = none)");
  cmd->add_option("--modes", o->mode_count, "mechanical modes reported (default: the Bha's modes)");
  cmd->add_option("--wob", o->wob,
                  "also the modes over WOB FROM:TO:COUNT [N], tracked by shape (MAC); the Bha's wob must be a "
                  "parameter");
  cmd->add_flag("!--no-plots", o->plots, "write no plots");
  cmd->callback([o, &exit_code] { exit_code = run_bha(*o); });
}

}  // namespace drillbond::app
