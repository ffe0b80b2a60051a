// Parsing: tinyxml2 -> Node tree with line numbers -> ModelSpec (schema-checked).
#include "xml/model_file.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace drillbond::xml {

namespace {

constexpr std::size_t kMaxFileBytes = 64u << 20;

// Internal form of one XML element before it is checked and typed.
struct Node {
  std::string tag;
  Attributes attributes;
  std::vector<Node> children;
  SourceLocation where;
};

// Allowed attributes per tag ('*' = the component tag, whose parameters are checked by type).
struct TagSchema {
  const char* tag;
  std::vector<const char*> required;
  std::vector<const char*> optional;
};

const std::vector<TagSchema>& schemas() {
  static const std::vector<TagSchema> s = {
      {"model", {"name"}, {"description"}},
      {"parameter", {"name", "value"}, {"unit", "description"}},
      {"element",
       {"id", "type"},
       {"value", "compliance", "stiffness", "inertance", "resistance", "effort", "flow", "ratio", "q0", "p0", "laws",
        "initial", "description"}},
      {"bond", {"from", "to"}, {}},
      {"component", {"id", "type"}, {}},  // + type parameters
      {"point", {"name", "x"}, {}},
      {"connect", {"from", "to"}, {}},
      {"port", {"name", "element"}, {"description"}},
      {"probe", {"name"}, {"element", "quantity", "component", "output", "unit"}},
      {"simulation",
       {},
       {"t_end", "dt_out", "integrator", "accuracy", "max_step", "events", "format", "codegen", "start"}},
      {"case", {"name"}, {"description"}},
      {"set", {"name", "value"}, {}},
      {"plot",
       {"name", "y"},
       {"x", "title", "x_label", "y_label", "cases", "equal_aspect", "hline", "vline", "style", "from", "to",
        "sample_period"}},
      {"metric", {"name", "value"}, {"from", "to", "unit", "description"}},
  };
  return s;
}

const TagSchema* schema(const std::string& tag) {
  for (const auto& s : schemas())
    if (tag == s.tag) return &s;
  return nullptr;
}

std::string join(const std::vector<const char*>& v) {
  std::string s;
  for (const auto* x : v) s += (s.empty() ? "" : ", ") + std::string(x);
  return s;
}

Node convert(const tinyxml2::XMLElement* e, const std::string& file, int depth) {
  Node n;
  n.tag = e->Name();
  n.where = {file, e->GetLineNum()};
  if (depth > 64) throw ModelError(n.where, "elements nested more than 64 deep");
  for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
    if (n.attributes.count(a->Name()))
      throw ModelError(n.where, "<" + n.tag + ">: attribute '" + a->Name() + "' given twice");
    n.attributes[a->Name()] = Attribute{a->Value(), n.where};
  }
  for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
    n.children.push_back(convert(c, file, depth + 1));
  return n;
}

// Every schema error of n's attributes; true when its required attributes are all there.
bool check_attributes(const Node& n, bool allow_extra, std::vector<ModelError>& errors) {
  const TagSchema* s = schema(n.tag);
  bool complete = true;
  for (const char* r : s->required)
    if (!n.attributes.count(r)) {
      errors.emplace_back(n.where, "<" + n.tag + "> needs attribute '" + r + "'");
      complete = false;
    }
  if (allow_extra) return complete;
  for (const auto& [name, a] : n.attributes) {
    bool ok = false;
    for (const char* r : s->required) ok = ok || name == r;
    for (const char* o : s->optional) ok = ok || name == o;
    if (!ok) {
      std::vector<const char*> all = s->required;
      all.insert(all.end(), s->optional.begin(), s->optional.end());
      errors.emplace_back(a.where, "<" + n.tag + ">: unknown attribute '" + name + "' (allowed: " + join(all) + ")");
    }
  }
  return complete;
}

// Checks the children of `parent` (and theirs) against the schema; returns the ones whose tag is
// known and whose required attributes are present (the others are reported in `errors`).
std::vector<const Node*> checked_children(const Node& parent, const std::set<std::string>& allowed,
                                          std::vector<ModelError>& errors) {
  std::vector<const Node*> usable;
  for (const auto& c : parent.children) {
    if (!allowed.count(c.tag)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("<" + a + ">");
      errors.emplace_back(c.where,
                          "unknown element <" + c.tag + "> inside <" + parent.tag + ">" +
                              (allowed.empty() ? std::string(" (it takes no children)") : " (allowed: " + list + ")"));
      continue;
    }
    bool ok = check_attributes(c, c.tag == "component", errors);
    const auto errors_before = errors.size();
    if (c.tag == "component") {
      // A component's other children (<section> of a Bha, ...) are checked against its type at build.
      for (const auto& k : c.children)
        if (k.tag == "point" && check_attributes(k, false, errors)) checked_children(k, {}, errors);
    } else {
      checked_children(c, c.tag == "case" ? std::set<std::string>{"set"} : std::set<std::string>{}, errors);
    }
    ok = ok && errors.size() == errors_before;
    if (ok) usable.push_back(&c);
  }
  return usable;
}

std::vector<std::string> split_list(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(s);
  while (std::getline(is, cur, sep)) {
    const auto b = cur.find_first_not_of(" \t\n");
    const auto e = cur.find_last_not_of(" \t\n");
    if (b != std::string::npos) out.push_back(cur.substr(b, e - b + 1));
  }
  return out;
}

// Names an expression gives a meaning of its own: law inputs (q, p, f, e and the field ports q1..,
// p1.., f1..), time t, the constants and the functions. A parameter of that name would be bound
// as a constant in its place and silently change the law.
std::string reserved_meaning(const std::string& name) {
  static const std::set<std::string> functions = {"sin",  "cos",   "tan",   "asin",  "acos", "atan",  "sinh", "cosh",
                                                  "tanh", "asinh", "acosh", "atanh", "log2", "log10", "log",  "ln",
                                                  "exp",  "sqrt",  "sign",  "rint",  "abs",  "min",   "max",  "sum",
                                                  "avg",  "pos",   "step",  "clamp", "delay"};
  if (name == "t") return "the time in laws and sources";
  if (name == "q" || name == "p") return "the state input of a C or I law";
  if (name == "f" || name == "e") return "the flow / effort input of an R law";
  if (name.size() > 1 && (name[0] == 'q' || name[0] == 'p' || name[0] == 'f') && name[1] != '0' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos)
    return "a port input of a C-, I- or R-field law";
  if (name == "pi" || name == "_pi" || name == "_e") return "a built-in constant";
  if (functions.count(name)) return "a built-in function";
  return {};
}

// Why `name` cannot name a parameter, or "".
std::string parameter_name_problem(const std::string& name) {
  const bool identifier = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
                          std::all_of(name.begin(), name.end(),
                                      [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (!identifier)
    return "parameter name '" + name +
           "' is not a name expressions can use: letters, digits and '_', starting with a letter or '_'";
  if (const auto meaning = reserved_meaning(name); !meaning.empty())
    return "parameter name '" + name + "' is reserved: it is " + meaning +
           " in expressions; choose another name (reserved: t, q, p, f, e, q1.., p1.., f1.., pi, _pi, _e and the "
           "function names)";
  return {};
}

const std::map<std::string, SimulationSetting>& simulation_attributes() {
  using S = SimulationSetting;
  static const std::map<std::string, SimulationSetting> m = [] {
    std::map<std::string, SimulationSetting> out;
    for (S s : {S::TEnd, S::DtOut, S::Integrator, S::Accuracy, S::MaxStep, S::Events, S::Format, S::Codegen, S::Start})
      out[attribute_name(s)] = s;
    return out;
  }();
  return m;
}

// Reads the checked <model> tree into the typed spec; every problem goes to `errors`.
class SpecReader {
 public:
  SpecReader(ModelSpec& spec, std::vector<ModelError>& errors) : spec_(spec), errors_(errors) {}

  void read(const Node& root) {
    spec_.where = root.where;
    check_attributes(root, false, errors_);
    spec_.name = text(root, "name");
    if (spec_.name.empty()) error(root.where, "<model> has an empty name");
    else check_output_name("model", spec_.name, root.where);
    const auto children = checked_children(root,
                                           {"parameter", "element", "bond", "component", "connect", "port", "probe",
                                            "simulation", "case", "plot", "metric"},
                                           errors_);
    for (const Node* c : children) read_child(*c);
  }

 private:
  void error(const SourceLocation& where, const std::string& message) { errors_.emplace_back(where, message); }

  static std::string text(const Node& n, const char* name) {
    const auto it = n.attributes.find(name);
    return it == n.attributes.end() ? std::string() : it->second.value;
  }
  static std::optional<Attribute> optional(const Node& n, const char* name) {
    const auto it = n.attributes.find(name);
    if (it == n.attributes.end()) return std::nullopt;
    return it->second;
  }
  static Attributes all_but(const Node& n, std::initializer_list<const char*> skip) {
    Attributes out = n.attributes;
    for (const char* k : skip) out.erase(k);
    return out;
  }

  void check_output_name(const std::string& what, const std::string& name, const SourceLocation& where) {
    if (const auto problem = output_name_problem(name); !problem.empty())
      error(where, what + " name '" + name + "' " + problem);
  }

  void read_child(const Node& c) {
    if (c.tag == "parameter") parameter(c);
    else if (c.tag == "element")
      spec_.elements.push_back({text(c, "id"), text(c, "type"), all_but(c, {"id", "type"}), c.where});
    else if (c.tag == "component") component(c);
    else if (c.tag == "bond") spec_.bonds.push_back({c.attributes.at("from"), c.attributes.at("to"), c.where});
    else if (c.tag == "connect") spec_.connections.push_back({c.attributes.at("from"), c.attributes.at("to"), c.where});
    else if (c.tag == "port") spec_.ports.push_back({text(c, "name"), text(c, "element"), c.where});
    else if (c.tag == "probe") probe(c);
    else if (c.tag == "simulation") simulation(c);
    else if (c.tag == "case") case_spec(c);
    else if (c.tag == "plot") plot(c);
    else if (c.tag == "metric") metric(c);
  }

  void parameter(const Node& c) {
    const auto n = text(c, "name");
    if (const auto problem = parameter_name_problem(n); !problem.empty()) return error(c.where, problem);
    for (const auto& p : spec_.parameters)
      if (p.name == n) return error(c.where, "parameter '" + n + "' defined twice");
    spec_.parameters.push_back({n, c.attributes.at("value"), text(c, "unit"), c.where});
  }

  void component(const Node& c) {
    ComponentSpec cs{text(c, "id"), text(c, "type"), all_but(c, {"id", "type"}), {}, {}, c.where};
    for (const auto& p : c.children) {
      if (p.tag == "point") cs.points.push_back({text(p, "name"), p.attributes.at("x"), p.where});
      else
        cs.children.push_back({p.tag, p.attributes,
                               p.children.empty() ? std::nullopt : std::optional(p.children.front().where), p.where});
    }
    spec_.components.push_back(std::move(cs));
  }

  void probe(const Node& c) {
    const auto n = text(c, "name");
    for (const auto& q : spec_.probe_names)
      if (q == n) return error(c.where, "probe '" + n + "' defined twice");
    if (n == "time") return error(c.where, "probe name 'time' is reserved for the time column");
    if (const auto problem = output_name_problem(n); !problem.empty())
      return error(c.where, "probe name '" + n + "' " + problem);
    spec_.probe_names.push_back(n);
    spec_.probes.push_back({n, optional(c, "element"), optional(c, "quantity"), optional(c, "component"),
                            optional(c, "output"), optional(c, "unit"), c.where});
  }

  void simulation(const Node& c) {
    if (spec_.simulation) return error(c.where, "more than one <simulation>");
    SimulationSpec sim;
    sim.where = c.where;
    for (const auto& [name, a] : c.attributes) sim.attributes[simulation_attributes().at(name)] = a;
    spec_.simulation = std::move(sim);
  }

  void case_spec(const Node& c) {
    CaseSpec cs;
    cs.name = text(c, "name");
    cs.where = c.where;
    if (const auto problem = output_name_problem(cs.name); !problem.empty())
      return error(c.where, "case name '" + cs.name + "' " + problem);
    for (const auto& s : spec_.cases)
      if (s.name == cs.name) return error(c.where, "case '" + cs.name + "' defined twice");
    for (const auto& s : c.children) cs.sets.emplace_back(text(s, "name"), text(s, "value"));
    spec_.cases.push_back(cs);
  }

  void plot(const Node& c) {
    PlotSpec p;
    p.where = c.where;
    p.name = text(c, "name");
    if (const auto problem = output_name_problem(p.name); !problem.empty())
      return error(c.where, "plot name '" + p.name + "' " + problem);
    p.y = split_list(text(c, "y"), ',');
    auto get = [&](const char* k, std::string& out) {
      if (auto it = c.attributes.find(k); it != c.attributes.end()) out = it->second.value;
    };
    get("x", p.x);
    get("title", p.title);
    get("x_label", p.x_label);
    get("y_label", p.y_label);
    get("cases", p.cases);
    const std::string eq = text(c, "equal_aspect");
    if (!eq.empty() && eq != "true" && eq != "false")
      return error(c.where, "<plot> equal_aspect must be true or false");
    p.equal_aspect = eq == "true";
    get("style", p.style);
    if (p.style != "line" && p.style != "points" && p.style != "linepoints")
      return error(c.where,
                   "<plot> '" + p.name + "': style must be line, points or linepoints (got '" + p.style + "')");
    get("from", p.from_expr);
    get("to", p.to_expr);
    get("sample_period", p.sample_period_expr);
    p.hline_exprs = split_list(text(c, "hline"), ',');
    p.vline_exprs = split_list(text(c, "vline"), ',');
    for (const auto& q : spec_.plots)
      if (q.name == p.name) return error(c.where, "plot '" + p.name + "' defined twice");
    if (p.y.empty()) return error(c.where, "<plot> '" + p.name + "' has no y series");
    spec_.plots.push_back(p);
  }

  void metric(const Node& c) {
    MetricSpec m;
    m.where = c.where;
    m.name = text(c, "name");
    m.expression = text(c, "value");
    m.from_expr = text(c, "from");
    m.to_expr = text(c, "to");
    m.unit = text(c, "unit");
    if (m.name.empty() || m.name == "case") return error(c.where, "<metric> needs a name other than '' and 'case'");
    const auto call = parse_metric_call(m.expression);
    if (!call)
      return error(c.where, "<metric> '" + m.name +
                                "': value must be FUNCTION(column), e.g. rate_rising(in_contact); got '" +
                                m.expression + "'");
    m.call = *call;
    for (const auto& q : spec_.metrics)
      if (q.name == m.name) return error(c.where, "metric '" + m.name + "' defined twice");
    spec_.metrics.push_back(m);
  }

  ModelSpec& spec_;
  std::vector<ModelError>& errors_;
};

void throw_errors(std::vector<ModelError> errors) {
  if (errors.empty()) return;
  std::stable_sort(errors.begin(), errors.end(),
                   [](const ModelError& a, const ModelError& b) { return a.where().line < b.where().line; });
  if (errors.size() == 1) throw errors.front();
  throw ModelErrors(std::move(errors));
}

ModelSpec from_document(tinyxml2::XMLDocument& doc, const std::string& file) {
  if (doc.Error()) {
    using tinyxml2::XMLError;
    std::string what;
    switch (doc.ErrorID()) {
      case XMLError::XML_ERROR_EMPTY_DOCUMENT:
        throw ModelError({file, 0}, "the file is empty; a model file starts with <model name=\"...\">");
      case XMLError::XML_ERROR_PARSING_ATTRIBUTE: what = "an attribute is malformed or given twice"; break;
      case XMLError::XML_ERROR_PARSING_ELEMENT: what = "an element is malformed or not closed"; break;
      case XMLError::XML_ERROR_MISMATCHED_ELEMENT: what = "a closing tag does not match its opening tag"; break;
      case XMLError::XML_ERROR_PARSING_COMMENT: what = "a comment is not closed"; break;
      case XMLError::XML_ERROR_PARSING_TEXT: what = "text outside elements could not be read"; break;
      case XMLError::XML_ELEMENT_DEPTH_EXCEEDED: what = "elements nested too deep"; break;
      default: what = tinyxml2::XMLDocument::ErrorIDToName(doc.ErrorID()); break;
    }
    throw ModelError({file, doc.ErrorLineNum()}, "malformed XML: " + what);
  }
  const auto* root_element = doc.RootElement();
  if (!root_element) throw ModelError({file, 1}, "no root element; a model file starts with <model name=\"...\">");
  const Node root = convert(root_element, file, 0);
  if (root.tag != "model")
    throw ModelError(root.where, "the root element is <" + root.tag + ">, expected <model name=\"...\">");
  ModelSpec spec;
  spec.file = file;
  std::vector<ModelError> errors;
  SpecReader(spec, errors).read(root);
  throw_errors(std::move(errors));
  // No build here: parsing stays linear in the include depth (a build per parse made nested
  // includes exponential). build() evaluates the simulation settings with the final parameters.
  return spec;
}

}  // namespace

ModelErrors::ModelErrors(std::vector<ModelError> errors)
    : ModelError(errors.front().where(), errors.front().detail()), errors_(std::move(errors)) {
  for (const auto& e : errors_) text_ += (text_.empty() ? "" : "\n") + std::string(e.what());
}

std::optional<MetricCall> parse_metric_call(const std::string& expression) {
  const auto open = expression.find('(');
  if (open == std::string::npos || open == 0 || expression.back() != ')' || open + 2 > expression.size() - 1)
    return std::nullopt;
  return MetricCall{expression.substr(0, open), expression.substr(open + 1, expression.size() - open - 2)};
}

const ParameterSpec* ModelSpec::parameter(const std::string& name) const {
  for (const auto& p : parameters)
    if (p.name == name) return &p;
  return nullptr;
}

std::string ModelSpec::parameter_unit(const std::string& name) const {
  const auto* p = parameter(name);
  return p ? p->unit : std::string();
}

std::string output_name_problem(const std::string& name) {
  if (name.empty()) return "is empty";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "contains a control character (tab, newline, ...)";
    if (c == ',' || c == '"')
      return "contains '" + std::string(1, c) + "', which would break the CSV header and run.json";
    if (c == '/' || c == '\\')
      return "contains '" + std::string(1, c) + "': it names a file or folder inside the output folder, not a path";
  }
  if (name == "." || name == "..") return "would write outside its own folder";
  if (name.front() == ' ' || name.back() == ' ') return "starts or ends with a space";
  return {};
}

ModelSpec parse_string(const std::string& text, const std::string& virtual_name) {
  if (text.size() > kMaxFileBytes) throw ModelError({virtual_name, 0}, "model text larger than 64 MiB");
  tinyxml2::XMLDocument doc;
  doc.Parse(text.c_str(), text.size());
  return from_document(doc, virtual_name);
}

ModelSpec parse_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ModelError({path, 0}, std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) throw ModelError({path, 0}, "file larger than 64 MiB; refusing to read it");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError({path, 0}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_string(ss.str(), path);
}

BuiltModel load_string(const std::string& text, const BuildOptions& options) {
  return build(parse_string(text), options);
}
BuiltModel load_file(const std::string& path, const BuildOptions& options) { return build(parse_file(path), options); }

}  // namespace drillbond::xml
