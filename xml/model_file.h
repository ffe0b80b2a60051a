#pragma once
// XML model files -> a parsed, line-numbered spec (ModelSpec) -> a compiled model. The spec is
// parsed once; build() turns it into a bond graph with parameter overrides applied, so sweeps
// and cases rebuild cheaply from the same spec without re-reading the file.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graph/compiled_model.h"
#include "graph/diagnostics.h"

namespace drillbond::xml {

struct Attribute {
  std::string value;
  SourceLocation where;
};
using Attributes = std::map<std::string, Attribute>;

// One XML element with its attributes and children, kept with line numbers.
struct Node {
  std::string tag;
  Attributes attributes;
  std::vector<Node> children;
  SourceLocation where;
};

struct SimulationSettings {
  double t_end = 1.0;
  double dt_out = 0.01;
  std::string integrator = "dopri5";  // the fastest method validated on the study models (docs/integrators.md)
  double accuracy = 1e-6;
  double max_step = 0.0;  // 0: no limit
  bool localize_events = true;
  bool codegen = false;  // run the generated RHS (graph/codegen.h); the interpreter is the fallback
};

struct CaseSpec {
  std::string name;
  std::vector<std::pair<std::string, std::string>> sets;  // parameter -> expression
  SourceLocation where;
};

struct PlotSpec {
  std::string name;
  std::string x = "time";          // a probe name or "time"
  std::vector<std::string> y;      // probe names (comma-separated in the file)
  std::string title, x_label, y_label;
  std::string cases;               // "" = one plot per case; "all" = one plot overlaying every case
  bool equal_aspect = false;
  std::string style = "line";      // line | points | linepoints
  std::vector<double> hlines, vlines;  // reference lines (expressions of parameters, evaluated)
  std::vector<std::string> hline_exprs, vline_exprs;
  SourceLocation where;
};

struct ModelSpec {
  std::string name;
  std::string file;  // path it was read from ("<string>" for in-memory)
  Node root;         // the <model> element
  std::vector<std::pair<std::string, Attribute>> parameters;  // in file order
  std::vector<CaseSpec> cases;
  std::vector<PlotSpec> plots;
  std::vector<std::string> probe_names;
};

// Parse a file (or text). Throws ModelError "file:line: error: ..." for malformed XML, a wrong
// root, unknown elements or attributes, duplicated or missing attributes.
ModelSpec parse_file(const std::string& path);
ModelSpec parse_string(const std::string& text, const std::string& virtual_name = "<string>");

struct BuildOptions {
  std::map<std::string, double> overrides;  // --set NAME=VALUE and <case> sets
  CompileOptions compile;
};

struct BuiltModel {
  std::unique_ptr<CompiledModel> model;
  SimulationSettings simulation;               // evaluated with the overrides
  std::map<std::string, double> parameters;    // final parameter values
  std::vector<std::string> probe_names;
  std::vector<std::string> probe_units;        // "" where unknown
  std::vector<std::string> notes;              // facts the components report (buckling, ...)
};

// Builds and compiles the model (all-or-nothing). Throws ModelError.
BuiltModel build(const ModelSpec& spec, const BuildOptions& options = {});

// Convenience for tests: parse + build.
BuiltModel load_string(const std::string& text, const BuildOptions& options = {});
BuiltModel load_file(const std::string& path, const BuildOptions& options = {});

// Parameter overrides of a case, evaluated on top of `base` overrides.
std::map<std::string, double> case_overrides(const ModelSpec& spec, const CaseSpec& c,
                                             const std::map<std::string, double>& base);

}  // namespace drillbond::xml
