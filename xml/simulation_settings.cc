#include "xml/simulation_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace drillbond::xml {

namespace {

std::string setting_value_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A rule broken by one or more settings; the first one given on the command line takes the blame.
struct BrokenRule {
  std::vector<SimulationSetting> settings;
  std::string message;
};

std::string setting_label(const SimulationSettings& s, SimulationSetting which) {
  if (s.from_command_line.count(which)) return option_name(which);
  return std::string("simulation ") + attribute_name(which);
}

std::optional<BrokenRule> broken_rule(const SimulationSettings& s, const std::vector<std::string>& integrators) {
  using S = SimulationSetting;
  auto label = [&](S which) { return setting_label(s, which); };
  if (!(std::isfinite(s.t_end) && s.t_end > 0))
    return BrokenRule{{S::TEnd},
                      label(S::TEnd) + " must be a finite number > 0 (got " + setting_value_text(s.t_end) + ")"};
  if (!(std::isfinite(s.dt_out) && s.dt_out > 0))
    return BrokenRule{{S::DtOut},
                      label(S::DtOut) + " must be a finite number > 0 (got " + setting_value_text(s.dt_out) + ")"};
  if (s.t_end / s.dt_out > kMaxOutputRows)
    return BrokenRule{{S::TEnd, S::DtOut},
                      label(S::TEnd) + " = " + setting_value_text(s.t_end) + " with " + label(S::DtOut) + " = " +
                          setting_value_text(s.dt_out) + " would write " + setting_value_text(s.t_end / s.dt_out) +
                          " output rows, more than 1e8; increase dt_out or shorten t_end"};
  if (!integrators.empty() && std::find(integrators.begin(), integrators.end(), s.integrator) == integrators.end()) {
    std::string names;
    for (const auto& n : integrators) names += (names.empty() ? "" : ", ") + n;
    return BrokenRule{{S::Integrator},
                      label(S::Integrator) + ": unknown integrator '" + s.integrator + "' (valid names: " + names +
                          "; `drillbond integrators` describes them)"};
  }
  if (!(s.accuracy >= kMinAccuracy && s.accuracy <= kMaxAccuracy))
    return BrokenRule{{S::Accuracy},
                      label(S::Accuracy) + " must be in [1e-14, 0.5] (got " + setting_value_text(s.accuracy) +
                          "; below 1e-14 no integrator can meet it in double precision)"};
  if (s.start != "initial" && s.start != "static")
    return BrokenRule{{S::Start}, label(S::Start) + " must be 'initial' or 'static' (got '" + s.start + "')"};
  if (s.format != "csv" && s.format != "h5")
    return BrokenRule{{S::Format}, label(S::Format) + " must be 'csv' or 'h5' (got '" + s.format + "')"};
  if (!(std::isfinite(s.max_step) && s.max_step >= 0))
    return BrokenRule{
        {S::MaxStep},
        label(S::MaxStep) + " must be a finite number >= 0, 0 = no limit (got " + setting_value_text(s.max_step) + ")"};
  if (s.max_step > 0 && s.max_step < s.t_end / kMaxStepsPerRun)
    return BrokenRule{{S::MaxStep, S::TEnd},
                      label(S::MaxStep) + " = " + setting_value_text(s.max_step) +
                          " would take more than 1e8 steps to reach t_end = " + setting_value_text(s.t_end) +
                          "; it must be 0 (no limit) or >= t_end * 1e-8"};
  return std::nullopt;
}

}  // namespace

const char* attribute_name(SimulationSetting s) {
  switch (s) {
    case SimulationSetting::TEnd: return "t_end";
    case SimulationSetting::DtOut: return "dt_out";
    case SimulationSetting::Integrator: return "integrator";
    case SimulationSetting::Accuracy: return "accuracy";
    case SimulationSetting::MaxStep: return "max_step";
    case SimulationSetting::Events: return "events";
    case SimulationSetting::Format: return "format";
    case SimulationSetting::Codegen: return "codegen";
    case SimulationSetting::Start: return "start";
  }
  return "?";
}

const char* option_name(SimulationSetting s) {
  switch (s) {
    case SimulationSetting::TEnd: return "--t-end";
    case SimulationSetting::DtOut: return "--dt-out";
    case SimulationSetting::Integrator: return "--integrator";
    case SimulationSetting::Accuracy: return "--accuracy";
    case SimulationSetting::MaxStep: return "--max-step";
    case SimulationSetting::Events: return "--no-events";
    case SimulationSetting::Format: return "--format";
    case SimulationSetting::Codegen: return "--codegen";
    case SimulationSetting::Start: return "--start";
  }
  return "?";
}

bool codegen_default() {
  const char* v = std::getenv("DRILLBOND_CODEGEN");
  return !(v && std::string(v) == "off");
}

void apply_overrides(SimulationSettings& s, const SimulationOverrides& o) {
  using S = SimulationSetting;
  auto take = [&](S which) { s.from_command_line.insert(which); };
  if (o.t_end) {
    s.t_end = *o.t_end;
    take(S::TEnd);
  }
  if (o.dt_out) {
    s.dt_out = *o.dt_out;
    take(S::DtOut);
  }
  if (o.accuracy) {
    s.accuracy = *o.accuracy;
    take(S::Accuracy);
  }
  if (o.max_step) {
    s.max_step = *o.max_step;
    take(S::MaxStep);
  }
  if (o.integrator) {
    s.integrator = *o.integrator;
    take(S::Integrator);
  }
  if (o.format) {
    s.format = *o.format;
    take(S::Format);
  }
  if (o.codegen) {
    s.codegen = *o.codegen;
    take(S::Codegen);
  }
  if (o.localize_events) {
    s.localize_events = *o.localize_events;
    take(S::Events);
  }
}

void validate(const SimulationSettings& s, const std::vector<std::string>& integrators) {
  const auto broken = broken_rule(s, integrators);
  if (!broken) return;
  for (auto which : broken->settings)
    if (s.from_command_line.count(which)) throw CommandLineSettingError(broken->message);
  for (auto which : broken->settings)
    if (auto it = s.in_file.find(which); it != s.in_file.end()) throw ModelError(it->second, broken->message);
  throw ModelError(s.simulation_element.known() ? s.simulation_element : SourceLocation{s.model_file, 0},
                   broken->message);
}

}  // namespace drillbond::xml
