// equations, modes, dot, components, integrators.
#include <Eigen/Dense>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "app/output.h"
#include "components/component.h"
#include "graph/dot.h"
#include "sim/integrator.h"
#include "sim/linear_analysis.h"
#include "xml/model_file.h"

namespace drillbond::app {

namespace {

struct ModelArgs {
  std::string model;
  std::vector<std::string> sets;
};

xml::BuiltModel build_from(const ModelArgs& a, bool audit = true) {
  xml::BuildOptions o;
  o.overrides = parse_sets(a.sets);
  o.compile.energy_audit = audit;
  return xml::build(xml::parse_file(a.model), o);
}

void add_model_args(CLI::App* cmd, ModelArgs& a) {
  cmd->add_option("model", a.model, "Model file (XML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", a.sets, "Parameter override NAME=VALUE (repeatable)");
}

std::vector<int> parse_orders(const std::string& s) {
  std::vector<int> out;
  std::istringstream is(s);
  for (std::string p; std::getline(is, p, ',');) {
    try {
      const int k = std::stoi(p);
      if (k < 1) throw std::invalid_argument("");
      out.push_back(k);
    } catch (const std::exception&) {
      throw CLI::ValidationError("--orders", "expected a comma-separated list of positive integers, got '" + s + "'");
    }
  }
  return out;
}

}  // namespace

void add_inspect_commands(CLI::App& app, int& exit_code) {
  {
    auto a = std::make_shared<ModelArgs>();
    auto* cmd = app.add_subcommand("equations", "Print the causal assignment and the state equations of a model");
    add_model_args(cmd, *a);
    cmd->callback([a, &exit_code] {
      auto b = build_from(*a);
      std::cout << b.model->equations_text();
      for (const auto& n : b.notes) std::cout << "note: " << n << "\n";
      exit_code = kOk;
    });
  }
  {
    auto a = std::make_shared<ModelArgs>();
    auto csv = std::make_shared<std::string>();
    auto orders = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("modes", "Natural frequencies and damping of the model linearised at its initial state");
    add_model_args(cmd, *a);
    cmd->add_option("--csv", *csv, "Also write the table as CSV (mode,frequency_hz,damping_ratio,kind[,critical_rpm_Kx...])");
    cmd->add_option("--orders", *orders, "Excitation orders for critical rotary speeds, e.g. 1,3 (N_crit = 60 f / k)");
    cmd->callback([a, csv, orders, &exit_code] {
      auto b = build_from(*a);
      auto& m = *b.model;
      Eigen::VectorXd x0(static_cast<Eigen::Index>(m.state_size()));
      m.initial_state(x0.data());
      const auto lin = linearize(m, 0.0, x0);
      const auto modes = modes_from_matrix(lin.A);
      const auto ks = orders->empty() ? std::vector<int>{} : parse_orders(*orders);
      std::ostringstream table;
      table << "mode,frequency_hz,damping_ratio,kind";
      for (int k : ks) table << ",critical_rpm_" << k << "x";
      table << "\n";
      std::cout << "Linearised at t = 0 (" << (lin.analytic ? "exact Jacobian of a linear model" : "finite-difference Jacobian")
                << "), " << lin.A.rows() << " states:\n";
      std::cout << std::setw(5) << "mode" << std::setw(16) << "frequency [Hz]" << std::setw(14) << "damping" << std::setw(13) << "kind";
      for (int k : ks) std::cout << std::setw(16) << ("crit. rpm " + std::to_string(k) + "x");
      std::cout << "\n";
      int n = 0;
      std::size_t neutral = 0;
      for (const auto& md : modes) {
        // Neutral (zero-eigenvalue) states carry no vibration: a contact spring inside its
        // clearance, a free rigid-body position. They are counted, not listed.
        if (md.kind == ModeKind::Neutral) { ++neutral; continue; }
        ++n;
        table << n << "," << format_double(md.frequency_hz) << "," << format_double(md.damping_ratio) << "," << to_string(md.kind);
        std::cout << std::setw(5) << n << std::setw(16) << std::setprecision(6) << md.frequency_hz << std::setw(14)
                  << md.damping_ratio << std::setw(13) << to_string(md.kind);
        for (int k : ks) {
          const double rpm = md.oscillatory ? 60.0 * md.frequency_hz / k : std::nan("");
          table << "," << (std::isfinite(rpm) ? format_double(rpm) : "");
          std::cout << std::setw(16) << rpm;
        }
        table << "\n";
        std::cout << "\n";
      }
      if (neutral) std::cout << neutral << " neutral state(s) with zero eigenvalue not listed (e.g. a contact inside its clearance)\n";
      for (const auto& note : b.notes) std::cout << "note: " << note << "\n";
      if (!csv->empty()) write_file_atomic(*csv, table.str());
      exit_code = kOk;
    });
  }
  {
    auto a = std::make_shared<ModelArgs>();
    auto out = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("dot", "Write the bond graph as Graphviz DOT (half-arrows: power; tees: causal strokes)");
    add_model_args(cmd, *a);
    cmd->add_option("-o,--output", *out, "Write to this file instead of standard output");
    cmd->callback([a, out, &exit_code] {
      auto b = build_from(*a);
      const std::string dot = to_dot(b.model->graph(), &b.model->causality(), xml::parse_file(a->model).name);
      if (out->empty()) std::cout << dot;
      else write_file_atomic(*out, dot);
      exit_code = kOk;
    });
  }
  {
    auto type = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("components", "List the component types, or show one type's parameters, ports and outputs");
    cmd->add_option("type", *type, "Component type to describe");
    cmd->callback([type, &exit_code] {
      if (type->empty()) {
        for (const auto* info : components::all_components())
          std::cout << std::left << std::setw(18) << info->type << info->summary << "\n";
        std::cout << "\n`drillbond components TYPE` shows one type's parameter table.\n";
        exit_code = kOk;
        return;
      }
      const auto* info = components::find_component(*type);
      if (!info) {
        std::cerr << "error: unknown component type '" << *type << "'; `drillbond components` lists them\n";
        exit_code = kModelError;
        return;
      }
      std::cout << components::describe_component(*info);
      exit_code = kOk;
    });
  }
  {
    auto* cmd = app.add_subcommand("integrators", "List the integrators --integrator accepts");
    cmd->callback([&exit_code] {
      for (const auto& i : integrator_catalog())
        std::cout << std::left << std::setw(22) << i.name << std::setw(10) << i.backend << (i.stiff ? "stiff  " : "       ")
                  << i.description << "\n";
      exit_code = kOk;
    });
  }
}

}  // namespace drillbond::app
