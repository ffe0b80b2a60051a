// build(): ModelSpec -> BondGraph (+ components, sub-models) -> CompiledModel. Phases:
// parameters, simulation settings, raw elements, components and sub-models, port use, consistent
// initial contact states, component build, bonds and connections, probes, compile. Each phase
// collects its errors and goes on with what did build; they are thrown together before compile.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "components/component.h"
#include "components/wob_check.h"
#include "numerics/cancellation.h"
#include "xml/component_children.h"
#include "xml/field_law.h"
#include "xml/model_file.h"
#include "xml/units.h"

namespace drillbond::xml {

namespace {

using components::Component;

struct Scope {
  const ModelSpec* spec = nullptr;
  std::string prefix;  // "" at top level, "lower." inside a sub-model
  std::map<std::string, double> params;
  std::map<std::string, Component*> components;  // by local id
  std::map<std::string, std::string> component_types;
  std::map<std::string, std::string> subports;  // "sub.port" (local) -> element id (global)
  std::set<std::string> elements;               // local ids of raw elements
  std::set<std::string> failed;                 // local ids of elements and components that did not build
};

// Work limits across the whole include tree (docs/reliability.md, "Limits").
constexpr std::size_t kMaxIncludedFiles = 1000;
constexpr std::uintmax_t kMaxIncludedBytes = 64u << 20;
constexpr std::size_t kMaxElements = 2'000'000;

// A number with an optional unit (xml/units.h), converted to `unit` (SI when "" or not in the table).
double evaluate_attribute(const Attribute& a, const std::map<std::string, double>& params, const std::string& what,
                          const std::string& unit = "") {
  try {
    return evaluate_quantity(a.value, params, unit);
  } catch (const std::invalid_argument& e) {
    throw ModelError(a.where, what + ": " + e.what());
  }
}

SimulationSettings evaluate_simulation(const ModelSpec& spec, const std::map<std::string, double>& params,
                                       const SimulationOverrides& command_line,
                                       const std::vector<std::string>& integrators) {
  SimulationSettings sim;
  sim.model_file = spec.file;
  using S = SimulationSetting;
  if (spec.simulation) {
    const auto& given = spec.simulation->attributes;
    sim.simulation_element = spec.simulation->where;
    auto number = [&](S which, double& out) {
      const auto it = given.find(which);
      if (it == given.end()) return;
      out = evaluate_attribute(it->second, params, std::string("simulation ") + attribute_name(which));
      sim.in_file[which] = it->second.where;
    };
    auto on_off = [&](S which, bool& out) {
      const auto it = given.find(which);
      if (it == given.end()) return;
      const auto& a = it->second;
      if (a.value != "on" && a.value != "off")
        throw ModelError(a.where, std::string("simulation ") + attribute_name(which) + " must be 'on' or 'off'");
      out = a.value == "on";
      sim.in_file[which] = a.where;
    };
    auto word = [&](S which, std::string& out) {
      const auto it = given.find(which);
      if (it == given.end()) return;
      out = it->second.value;
      sim.in_file[which] = it->second.where;
    };
    number(S::TEnd, sim.t_end);
    number(S::DtOut, sim.dt_out);
    number(S::Accuracy, sim.accuracy);
    number(S::MaxStep, sim.max_step);
    word(S::Integrator, sim.integrator);
    on_off(S::Events, sim.localize_events);
    on_off(S::Codegen, sim.codegen);
    word(S::Format, sim.format);
    word(S::Start, sim.start);
    if (const auto it = sim.in_file.find(S::Start); it != sim.in_file.end()) sim.start_where = it->second;
  }
  apply_overrides(sim, command_line);
  validate(sim, integrators);
  return sim;
}

// The errors of one build, thrown together (one alone as itself).
class ErrorList {
 public:
  // Runs f; a ModelError it throws is kept and false returned.
  template <class F>
  bool attempt(F&& f) {
    try {
      f();
      return true;
    } catch (const ModelErrors& e) {
      errors_.insert(errors_.end(), e.errors().begin(), e.errors().end());
    } catch (const ModelError& e) {
      errors_.push_back(e);
    }
    return false;
  }
  std::size_t size() const { return errors_.size(); }
  // Throws the errors in file order, those of `top_file` first (then the included files').
  void throw_if_any(const std::string& top_file = {}) {
    if (errors_.empty()) return;
    std::stable_sort(errors_.begin(), errors_.end(), [&top_file](const ModelError& a, const ModelError& b) {
      const auto key = [&top_file](const ModelError& e) {
        return std::make_tuple(e.where().file != top_file, e.where().file, e.where().line);
      };
      return key(a) < key(b);
    });
    if (errors_.size() == 1) throw errors_.front();
    throw ModelErrors(std::move(errors_));
  }

 private:
  std::vector<ModelError> errors_;
};

class Builder {
 public:
  explicit Builder(const BuildOptions& options) : options_(options) {}

  BuiltModel run(const ModelSpec& spec) {
    Scope top;
    top.spec = &spec;
    std::vector<std::string> stack{std::filesystem::weakly_canonical(spec.file).string()};
    BuiltModel out;
    add_model(top, options_.overrides, true, stack, [&] {
      // The settings need only the parameters: a bad one (an unknown integrator) is found before
      // the graph is built. A command-line value at fault is a usage error and stops here.
      errors_.attempt(
          [&] { out.simulation = evaluate_simulation(spec, top.params, options_.simulation, options_.integrators); });
      for (const auto& p : spec.plots) plot_references(spec, p, top.params);
    });
    errors_.throw_if_any(spec.file);
    out.parameters = top.params;
    out.probe_names = probe_names_;
    out.probe_units = probe_units_;
    out.notes = notes_;
    if (auto note = components::wob_disagreement_note(wob_claims_)) out.notes.push_back(*note);
    out.model = CompiledModel::compile(std::move(graph_), std::move(probes_), options_.compile);
    out.connections = std::move(connections_);
    for (auto& c : owned_) out.components.push_back(std::move(c));
    return out;
  }

 private:
  double number(const Scope& s, const Attribute& a, const std::string& what, const std::string& unit = "") const {
    return evaluate_attribute(a, s.params, what, unit);
  }

  static const Attribute* attr(const Attributes& attributes, const char* name) {
    auto it = attributes.find(name);
    return it == attributes.end() ? nullptr : &it->second;
  }

  // Every parameter value; false when one is missing (nothing else can be evaluated then).
  bool parameters(Scope& s, const std::map<std::string, double>& overrides, bool top) {
    bool ok = true;
    for (const auto& override_value : overrides)
      if (const auto& name = override_value.first; !s.spec->parameter(name)) {
        std::string list;
        for (const auto& p : s.spec->parameters) list += (list.empty() ? "" : ", ") + p.name;
        ok = false;
        errors_.attempt([&] {
          throw ModelError({s.spec->file, top ? 0 : s.spec->where.line},
                           "unknown parameter '" + name + "' given a value" + (top ? " (--set or <case>)" : "") +
                               "; the model's parameters are: " + (list.empty() ? "none" : list));
        });
      }
    for (const auto& p : s.spec->parameters) {
      if (auto it = overrides.find(p.name); it != overrides.end()) {
        s.params[p.name] = it->second;
        continue;
      }
      // A later parameter may use this one: stop at the first that does not evaluate.
      if (!errors_.attempt([&] { s.params[p.name] = number(s, p.value, "parameter '" + p.name + "'", p.unit); }))
        return false;
    }
    return ok;
  }

  LawPtr expression_law(const Scope& s, const ElementSpec& n, const Attribute& a,
                        std::vector<std::string> inputs) const {
    try {
      auto law = std::make_shared<ExpressionLaw>(a.value, std::move(inputs), s.params);
      // Names that are not inputs, t or parameters must be states; prefix them for sub-models.
      if (!s.prefix.empty() && !law->free_names().empty())
        throw ModelError(a.where, "state references inside an included model are not supported yet");
      return law;
    } catch (const std::invalid_argument& e) {
      throw ModelError(a.where, "element '" + n.id + "': " + e.what());
    }
  }

  LawPtr value_law(const Scope& s, const ElementSpec& n, const Attribute& a) const {
    auto law = expression_law(s, n, a, {});
    auto* ex = static_cast<ExpressionLaw*>(law.get());
    if (!ex->depends_on_time() && ex->free_names().empty()) {
      double v = 0;
      law->evaluate(nullptr, &v, {});
      if (!std::isfinite(v)) throw ModelError(a.where, "element '" + n.id + "': value is not finite");
      return std::make_shared<ConstantLaw>(v);
    }
    return law;
  }

  void element(Scope& s, const ElementSpec& n) {
    const std::string& id = n.id;
    const std::string& type = n.type;
    const auto kind = kind_from_name(type);
    if (!kind)
      throw ModelError(n.where, "element '" + id + "': unknown type '" + type +
                                    "' (types: Se, Sf, C, I, R, TF, GY, MTF, MGY, 0, 1, C-field, I-field, R-field)");
    Element e;
    e.id = s.prefix + id;
    e.kind = *kind;
    e.where = n.where;
    const auto& given = n.attributes;
    auto exactly_one = [&](std::vector<const char*> options) -> std::pair<const char*, const Attribute*> {
      std::pair<const char*, const Attribute*> found{nullptr, nullptr};
      for (const char* o : options)
        if (const auto* a = attr(given, o)) {
          if (found.second)
            throw ModelError(n.where, "element '" + id + "': give only one of '" + found.first + "' and '" + o + "'");
          found = {o, a};
        }
      if (!found.second) {
        std::string list;
        for (const char* o : options) list += (list.empty() ? "'" : ", '") + std::string(o) + "'";
        throw ModelError(n.where, "element '" + id + "' (" + type + ") needs one of " + list);
      }
      return found;
    };
    std::set<std::string> allowed{"id", "type", "description"};
    auto positive = [&](const char* what, double v, const Attribute& a) {
      if (!(v > 0)) {
        std::ostringstream os;
        os << "element '" << id << "': " << what << " must be > 0 (got " << a.value;
        if (a.value != std::to_string(v)) os << " = " << v;
        os << ")";
        throw ModelError(a.where, os.str());
      }
    };
    switch (*kind) {
      case ElementKind::Se:
      case ElementKind::Sf:
        e.law = value_law(s, n, *exactly_one({"value"}).second);
        allowed.insert("value");
        break;
      case ElementKind::C: {
        const auto [which, a] = exactly_one({"compliance", "stiffness", "effort"});
        if (std::string(which) == "effort") e.law = expression_law(s, n, *a, {"q"});
        else {
          const double v = number(s, *a, "element '" + id + "' " + which);
          if (std::string(which) == "compliance") {
            positive("compliance", v, *a);
            e.law = std::make_shared<LinearLaw>(1.0 / v, true);
          } else {
            if (v == 0) throw ModelError(a->where, "element '" + id + "': stiffness 0 is no spring; remove the C");
            e.law = std::make_shared<LinearLaw>(v);
          }
        }
        e.initial_state = {attr(given, "q0") ? number(s, *attr(given, "q0"), "element '" + id + "' q0") : 0.0};
        allowed.insert({"compliance", "stiffness", "effort", "q0"});
        break;
      }
      case ElementKind::I: {
        const auto [which, a] = exactly_one({"inertance", "flow"});
        if (std::string(which) == "flow") e.law = expression_law(s, n, *a, {"p"});
        else {
          const double v = number(s, *a, "element '" + id + "' inertance");
          positive("inertance", v, *a);
          e.law = std::make_shared<LinearLaw>(1.0 / v, true);
        }
        e.initial_state = {attr(given, "p0") ? number(s, *attr(given, "p0"), "element '" + id + "' p0") : 0.0};
        allowed.insert({"inertance", "flow", "p0"});
        break;
      }
      case ElementKind::R: {
        if (const auto* a = attr(given, "resistance")) {
          if (attr(given, "effort") || attr(given, "flow"))
            throw ModelError(n.where, "element '" + id + "': give 'resistance' or the laws 'effort'/'flow', not both");
          const double v = number(s, *a, "element '" + id + "' resistance");
          if (v < 0)
            throw ModelError(a->where,
                             "element '" + id + "': a negative resistance generates energy; resistance must be >= 0");
          e.law = std::make_shared<LinearLaw>(v);
        } else {
          const auto* ef = attr(given, "effort");
          const auto* fl = attr(given, "flow");
          if (!ef && !fl)
            throw ModelError(n.where,
                             "element '" + id + "' (R) needs 'resistance', or 'effort' (of f) and/or 'flow' (of e)");
          if (ef) e.law = expression_law(s, n, *ef, {"f"});
          if (fl) e.inverse = expression_law(s, n, *fl, {"e"});
        }
        allowed.insert({"resistance", "effort", "flow"});
        break;
      }
      case ElementKind::TF:
      case ElementKind::GY: {
        const auto* a = exactly_one({"ratio"}).second;
        e.law = std::make_shared<ConstantLaw>(number(s, *a, "element '" + id + "' ratio"));
        allowed.insert("ratio");
        break;
      }
      case ElementKind::MTF:
      case ElementKind::MGY:
        e.law = value_law(s, n, *exactly_one({"ratio"}).second);
        allowed.insert("ratio");
        break;
      case ElementKind::Zero:
      case ElementKind::One: break;
      case ElementKind::CField:
      case ElementKind::IField:
      case ElementKind::RField: {
        const auto* a = exactly_one({"laws"}).second;
        std::vector<std::string> parts;
        std::istringstream is(a->value);
        for (std::string p; std::getline(is, p, ';');) parts.push_back(p);
        const char* prefix = *kind == ElementKind::CField ? "q" : (*kind == ElementKind::IField ? "p" : "f");
        try {
          e.law = std::make_shared<FieldExpressionLaw>(parts, prefix, s.params);
        } catch (const std::invalid_argument& ex) {
          throw ModelError(a->where, "element '" + id + "': " + ex.what());
        }
        if (const auto* init = attr(given, "initial")) {
          std::istringstream iv(init->value);
          for (std::string p; std::getline(iv, p, ';');)
            e.initial_state.push_back(number(s, Attribute{p, init->where}, "element '" + id + "' initial"));
        }
        allowed.insert({"laws", "initial"});
        break;
      }
    }
    for (const auto& [name, a] : given)
      if (!allowed.count(name)) {
        std::string list;
        for (const auto& x : allowed) list += (list.empty() ? "" : ", ") + x;
        throw ModelError(a.where, "element '" + id + "' (" + type + "): attribute '" + name +
                                      "' does not apply (allowed: " + list + ")");
      }
    s.elements.insert(id);
    graph_.add_element(std::move(e));
  }

  void component(Scope& s, const ComponentSpec& n, std::vector<std::string>& stack) {
    const std::string& id = n.id;
    const std::string& type = n.type;
    if (id.find('.') != std::string::npos) throw ModelError(n.where, "component id '" + id + "' must not contain '.'");
    if (s.components.count(id) || s.component_types.count(id))
      throw ModelError(n.where, "duplicate component id '" + id + "'");
    throw_if_cancelled("model build");
    if (type == "model") return submodel(s, n, stack);
    owned_.push_back(create_component_from_spec(n, s.prefix + id, s.params));
    if (const auto w = n.parameters.find("wob"); w != n.parameters.end())
      wob_claims_.push_back({s.prefix + id, number(s, w->second, "component '" + id + "' parameter 'wob'", "N")});
    s.components[id] = owned_.back().get();
    s.component_types[id] = type;
  }

  void submodel(Scope& s, const ComponentSpec& n, std::vector<std::string>& stack) {
    const std::string& id = n.id;
    const auto* file = attr(n.parameters, "file");
    if (!file) throw ModelError(n.where, "component '" + id + "' of type 'model' needs attribute 'file'");
    namespace fs = std::filesystem;
    const fs::path base = fs::path(s.spec->file).parent_path();
    const fs::path path = fs::path(file->value).is_absolute() ? fs::path(file->value) : base / file->value;
    const std::string canon = fs::weakly_canonical(path).string();
    for (const auto& f : stack)
      if (f == canon)
        throw ModelError(
            file->where, "model '" + file->value + "' includes itself (include chain: " + [&] {
              std::string c;
              for (const auto& x : stack) c += x + " -> ";
              return c + canon;
            }() + ")");
    if (stack.size() > 16) throw ModelError(file->where, "models included more than 16 deep");
    if (!fs::exists(path))
      throw ModelError(file->where, "component '" + id + "': model file '" + path.string() + "' not found");
    // Depth alone does not bound the work: a few includes per file over a dozen levels is 3^12
    // models. Count every included file, its bytes and the elements they add, over the whole tree.
    std::error_code size_error;
    const auto bytes = fs::file_size(path, size_error);
    included_bytes_ += size_error ? 0 : bytes;
    if (++included_files_ > kMaxIncludedFiles || included_bytes_ > kMaxIncludedBytes)
      throw ModelError(file->where, "include limit: including '" + file->value + "' makes " +
                                        std::to_string(included_files_) + " included model files (" +
                                        std::to_string(included_bytes_) + " bytes) in total; at most " +
                                        std::to_string(kMaxIncludedFiles) + " files and 64 MiB are read across all " +
                                        "includes (each include of a file counts; includes multiply level by level)");
    specs_.push_back(std::make_unique<ModelSpec>(parse_file(path.string())));
    Scope sub;
    sub.spec = specs_.back().get();
    sub.prefix = s.prefix + id + ".";
    std::map<std::string, double> overrides;
    for (const auto& [name, a] : n.parameters)
      if (name != "file") overrides[name] = number(s, a, "component '" + id + "' parameter '" + name + "'");
    stack.push_back(canon);
    const auto errors_before = errors_.size();
    add_model(sub, overrides, false, stack);
    stack.pop_back();
    if (errors_.size() > errors_before) s.failed.insert(id);  // its ports may name elements that are not there
    if (graph_.element_count() > kMaxElements)
      throw ModelError(file->where, "include limit: after including '" + file->value + "' the model has " +
                                        std::to_string(graph_.element_count()) + " bond-graph elements; at most " +
                                        std::to_string(kMaxElements) + " are built");
    for (const auto& port : sub.spec->ports) s.subports[id + "." + port.name] = sub.prefix + port.element;
    s.component_types[id] = "model";
  }

  struct End {
    std::string element;
    Component* component = nullptr;
    std::string port;
  };

  // The element a <connect> end names; nullopt when it names an element or component that failed
  // to build (already reported).
  std::optional<End> resolve(Scope& s, const Attribute& a, const char* role, components::Wiring& wiring) {
    const std::string& ref = a.value;
    const auto dot = ref.find('.');
    if (s.failed.count(ref.substr(0, dot))) return std::nullopt;
    if (dot != std::string::npos) {
      const std::string cid = ref.substr(0, dot), port = ref.substr(dot + 1);
      if (auto it = s.components.find(cid); it != s.components.end()) {
        try {
          return End{wiring.attach(*it->second, port).element, it->second, port};
        } catch (const ModelError& e) {
          throw ModelError(a.where, std::string("connect ") + role + ": " + e.detail());
        }
      }
      if (auto it = s.subports.find(ref); it != s.subports.end()) return End{it->second, nullptr, ""};
      if (s.component_types.count(cid))
        throw ModelError(a.where,
                         std::string("connect ") + role + ": included model '" + cid + "' has no port '" + port + "'");
    }
    if (s.elements.count(ref)) return End{s.prefix + ref, nullptr, ""};
    throw ModelError(a.where, std::string("connect ") + role + " '" + ref +
                                  "': no component port or element of that name" +
                                  (dot == std::string::npos ? " (write component.port, e.g. bha.contact)" : ""));
  }

  void add_model(
      Scope& s, const std::map<std::string, double>& overrides, bool top, std::vector<std::string>& stack,
      const std::function<void()>& after_parameters = [] {}) {
    if (!parameters(s, overrides, top)) return;
    after_parameters();
    const auto& spec = *s.spec;
    // An element or component that failed is left out of the connections and probes that name it
    // (their errors would only repeat it); a duplicate id leaves the first one in place.
    const auto failed = [&s](const std::string& id) {
      if (!s.elements.count(id) && !s.components.count(id) && !s.component_types.count(id)) s.failed.insert(id);
    };
    for (const auto& e : spec.elements)
      if (!errors_.attempt([&] { element(s, e); })) failed(e.id);
    for (const auto& c : spec.components)
      if (!errors_.attempt([&] { component(s, c, stack); })) failed(c.id);
    struct Connection {
      End from, to;
      SourceLocation where;
    };
    std::vector<Connection> connections;
    components::Wiring wiring;
    const auto wired = [](const End& e) { return components::Wiring::End{e.component, e.port, e.element}; };
    for (const auto& c : spec.connections) {
      std::optional<End> from, to;
      errors_.attempt([&] { from = resolve(s, c.from, "from", wiring); });
      errors_.attempt([&] { to = resolve(s, c.to, "to", wiring); });
      if (from && to) {
        if (errors_.attempt([&] { wiring.connect(wired(*from), wired(*to), c.where); }))
          connections.push_back({*from, *to, c.where});
      } else if (from || to) {
        // The other end is at fault (reported already) or names what did not build: the live end still
        // counts as connected, so that its component does not report the port unconnected as well. It
        // gets no bond and nothing is compiled, as an error stands.
        const components::Wiring::End unbuilt = components::Wiring::plain("");
        if (from && from->component) wiring.connect(wired(*from), unbuilt, c.where);
        if (to && to->component) wiring.connect(unbuilt, wired(*to), c.where);
      }
    }
    for (const auto& c : connections)
      if (c.from.component && c.to.component)
        connections_.push_back({c.from.component, c.from.port, c.to.component, c.to.port});
    // End types and initial displacements (a contact starts where the point it touches starts). The
    // raw <bond>s are bonded after the components, but an end on a junction must see what they put there.
    std::vector<components::Wiring::ElementPair> raw_bonds;
    for (const auto& b : spec.bonds) raw_bonds.emplace_back(s.prefix + b.from.value, s.prefix + b.to.value);
    if (!errors_.attempt([&] { wiring.resolve(graph_, raw_bonds); })) return;
    for (const auto& c : spec.components) {
      const auto it = s.components.find(c.id);
      if (it == s.components.end()) continue;
      Component* comp = it->second;
      if (!errors_.attempt([&] { wiring.build(*comp, graph_); })) {
        s.failed.insert(c.id);
        continue;
      }
      for (const auto& note : comp->notes()) notes_.push_back(comp->id() + ": " + note);
    }
    for (const auto& b : spec.bonds) {
      if (s.failed.count(b.from.value) || s.failed.count(b.to.value)) continue;
      errors_.attempt([&] {
        for (const auto* x : {&b.from, &b.to})
          if (!s.elements.count(x->value))
            throw ModelError(
                x->where,
                "bond end '" + x->value + "' is not an element of this model" +
                    (x->value.find('.') != std::string::npos ? " (to join component ports use <connect>)" : ""));
        graph_.add_bond(s.prefix + b.from.value, s.prefix + b.to.value, b.where);
      });
    }
    for (const auto& c : connections) {
      if ((c.from.component && s.failed.count(local_id(s, c.from.component))) ||
          (c.to.component && s.failed.count(local_id(s, c.to.component))))
        continue;
      errors_.attempt([&] { graph_.add_bond(c.from.element, c.to.element, c.where); });
    }
    if (top)
      for (const auto& p : spec.probes) errors_.attempt([&] { probe(s, p); });
  }

  // A <plot>'s columns name declared probes (or time) and its reference lines evaluate.
  void plot_references(const ModelSpec& spec, const PlotSpec& p, const std::map<std::string, double>& params) {
    std::vector<std::string> names{p.x};
    names.insert(names.end(), p.y.begin(), p.y.end());
    for (const auto& name : names)
      if (name != "time" && std::find(spec.probe_names.begin(), spec.probe_names.end(), name) == spec.probe_names.end())
        errors_.attempt([&] { throw ModelError(p.where, "plot '" + p.name + "': no probe named '" + name + "'"); });
    for (const auto* exprs : {&p.hline_exprs, &p.vline_exprs})
      for (const auto& e : *exprs)
        errors_.attempt([&] {
          try {
            evaluate_constant_expression(e, params);
          } catch (const std::exception& ex) {
            throw ModelError(p.where, "plot '" + p.name + "': reference line '" + e + "': " + ex.what());
          }
        });
  }

  static std::string local_id(const Scope& s, const Component* c) {
    for (const auto& [id, comp] : s.components)
      if (comp == c) return id;
    return {};
  }

  void probe(Scope& s, const ProbeRequest& c) {
    ProbeSpec p;
    p.name = c.name;
    p.where = c.where;
    std::string unit = c.unit ? c.unit->value : "";
    if (c.element.has_value() == c.component.has_value())
      throw ModelError(
          c.where,
          "probe '" + p.name + "' needs either element=\"...\" (with quantity) or component=\"...\" (with output)");
    if (c.element) {
      if (c.output) throw ModelError(c.where, "probe '" + p.name + "': 'output' goes with component=, not element=");
      const std::string q = c.quantity ? c.quantity->value : "state";
      const auto quantity = probe_quantity_from_name(q);
      if (!quantity)
        throw ModelError(c.where, "probe '" + p.name + "': unknown quantity '" + q + "' (effort, flow, state, power)");
      p.quantity = *quantity;
      p.element = c.element->value;
      if (s.failed.count(p.element.substr(0, p.element.find('.')))) return;
    } else {
      if (c.quantity)
        throw ModelError(c.where, "probe '" + p.name + "': 'quantity' goes with element=, not component=");
      if (!c.output)
        throw ModelError(c.where,
                         "probe '" + p.name + "' on component '" + c.component->value + "' needs output=\"...\"");
      if (s.failed.count(c.component->value)) return;
      auto it = s.components.find(c.component->value);
      if (it == s.components.end())
        throw ModelError(c.component->where, "probe '" + p.name + "': unknown component '" + c.component->value + "'");
      p.quantity = ProbeQuantity::Custom;
      try {
        p.custom = it->second->output(c.output->value);
      } catch (const ModelError& e) {
        throw ModelError(c.output->where, "probe '" + p.name + "': " + e.detail());
      }
      if (unit.empty()) unit = output_unit(s.component_types.at(c.component->value), c.output->value);
    }
    probe_names_.push_back(p.name);
    probe_units_.push_back(unit);
    probes_.push_back(std::move(p));
  }

  static std::string output_unit(const std::string& type, const std::string& output) {
    const auto* info = components::find_component(type);
    return info ? components::output_unit(*info, output).value_or("") : "";
  }

  const BuildOptions& options_;
  ErrorList errors_;
  BondGraph graph_;
  std::vector<ProbeSpec> probes_;
  std::vector<std::string> probe_names_, probe_units_, notes_;
  std::vector<components::WobClaim> wob_claims_;  // explicit wob attributes, checked for agreement
  std::vector<std::unique_ptr<Component>> owned_;
  std::vector<BuiltModel::Connection> connections_;
  std::vector<std::unique_ptr<ModelSpec>> specs_;
  std::size_t included_files_ = 0;
  std::uintmax_t included_bytes_ = 0;
};

}  // namespace

BuiltModel build(const ModelSpec& spec, const BuildOptions& options) { return Builder(options).run(spec); }

std::map<std::string, double> parameter_values(const ModelSpec& spec, const std::map<std::string, double>& overrides) {
  std::map<std::string, double> params;
  for (const auto& p : spec.parameters) {
    if (auto it = overrides.find(p.name); it != overrides.end()) params[p.name] = it->second;
    else params[p.name] = evaluate_attribute(p.value, params, "parameter '" + p.name + "'", p.unit);
  }
  return params;
}

SimulationSettings simulation_settings(const ModelSpec& spec, const std::map<std::string, double>& overrides,
                                       const SimulationOverrides& command_line,
                                       const std::vector<std::string>& integrators) {
  return evaluate_simulation(spec, parameter_values(spec, overrides), command_line, integrators);
}

std::map<std::string, double> case_overrides(const ModelSpec& spec, const CaseSpec& c,
                                             const std::map<std::string, double>& base) {
  std::map<std::string, double> out = base;
  // Case values may use the model's parameters (at their defaults or --set values).
  const auto params = parameter_values(spec, base);
  for (const auto& [name, expr] : c.sets) {
    if (!params.count(name)) {
      std::string list;
      for (const auto& kv : params) list += (list.empty() ? "" : ", ") + kv.first;
      throw ModelError(c.where, "case '" + c.name + "' sets unknown parameter '" + name +
                                    "' (parameters: " + (list.empty() ? "none" : list) + ")");
    }
    try {
      out[name] = evaluate_constant_expression(expr, params);
    } catch (const std::invalid_argument& e) {
      throw ModelError(c.where, "case '" + c.name + "' set '" + name + "': " + e.what());
    }
  }
  return out;
}

}  // namespace drillbond::xml
