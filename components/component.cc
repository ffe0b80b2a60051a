#include "components/component.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "components/child_elements.h"

namespace drillbond::components {

namespace {
std::string join_names(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
const ComponentType* find_type(const std::string& type) {
  for (const auto& e : builtin_component_types())
    if (e.info.type == type) return &e;
  return nullptr;
}
// Does `name` match the table pattern `pattern`? <point> takes a non-empty run without '.', <n>,
// <j> and <k> a run of digits.
bool matches_pattern(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, s = 0;
  while (p < pattern.size()) {
    if (pattern[p] == '<') {
      const auto close = pattern.find('>', p);
      if (close == std::string::npos) return false;
      const bool digits = pattern.compare(p, close - p + 1, "<point>") != 0;
      const std::size_t start = s;
      while (s < name.size() && (digits ? (name[s] >= '0' && name[s] <= '9') : name[s] != '.')) ++s;
      if (s == start) return false;
      p = close + 1;
    } else {
      if (s >= name.size() || name[s] != pattern[p]) return false;
      ++p;
      ++s;
    }
  }
  return s == name.size();
}
PortEnd opposite(PortEnd e) { return e == PortEnd::MassLike ? PortEnd::SpringLike : PortEnd::MassLike; }
bool concrete(PortEnd e) { return e == PortEnd::MassLike || e == PortEnd::SpringLike; }
}  // namespace

const char* port_domain_name(PortDomain domain) {
  switch (domain) {
    case PortDomain::Lateral: return "lateral";
    case PortDomain::Axial: return "axial";
    case PortDomain::Rotational: return "rotational";
  }
  return "?";
}

const char* port_end_name(PortEnd end) {
  switch (end) {
    case PortEnd::MassLike: return "mass-like";
    case PortEnd::SpringLike: return "spring-like";
    case PortEnd::Either: return "either (from the connection)";
    case PortEnd::ByParameters: return "by parameters";
  }
  return "?";
}

std::optional<double> ComponentArgs::find(const std::string& name) const {
  const auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

void Component::fail(const std::string& message) const {
  throw ModelError(where_, "component '" + id_ + "': " + message);
}

void Component::unknown_port(const std::string& port, const std::vector<std::string>& known) const {
  fail("has no port '" + port + "' (ports: " + join_names(known) + ")");
}

void Component::unknown_output(const std::string& name, const std::vector<std::string>& known) const {
  fail("has no output '" + name + "' (outputs: " + join_names(known) + ")");
}

// ---- build context and wiring -----------------------------------------------------------------

BondGraph& BuildContext::graph() const {
  if (!graph_) throw std::logic_error("BuildContext without a graph");
  return *graph_;
}

const std::vector<Peer>& BuildContext::peers(const std::string& port) const {
  static const std::vector<Peer> none;
  const auto it = peers_.find(port);
  return it == peers_.end() ? none : it->second;
}

std::optional<PortEnd> BuildContext::end(const std::string& port) const {
  const auto it = ends_.find(port);
  if (it == ends_.end()) return std::nullopt;
  return it->second;
}

std::optional<double> BuildContext::peer_initial_displacement(const std::string& port) const {
  for (const auto& p : peers(port))
    if (p.initial_displacement) return p.initial_displacement;
  return std::nullopt;
}

const PortInfo* find_port_info(const ComponentInfo& info, const std::string& declared) {
  for (const auto& p : info.ports)
    if (p.name == declared) return &p;
  return nullptr;
}

Wiring::PortState& Wiring::state(const End& e) { return ports_[{e.component, e.port}]; }

Wiring::End Wiring::attach(Component& component, const std::string& port) {
  const PortRef ref = component.port(port);
  const ComponentInfo* info = find_component(component.type());
  const PortInfo* pi = info ? find_port_info(*info, ref.declared) : nullptr;
  if (!pi)
    throw std::logic_error("component type '" + component.type() + "': port '" + port + "' is declared as '" +
                           ref.declared + "', which its table does not list");
  auto& st = ports_[{&component, port}];
  st.info = pi;
  if (ref.end) st.end = ref.end;
  else if (concrete(pi->end)) st.end = pi->end;
  if (pi->max_connections != 0 && st.count >= pi->max_connections)
    throw ModelError(component.where(),
                     "component '" + component.id() + "': port '" + port + "' is connected more than once (it takes " +
                         (pi->max_connections == 1 ? std::string("one connection")
                                                   : std::to_string(pi->max_connections) + " connections") +
                         ")");
  ++st.count;
  return End{&component, port, ref.element};
}

void Wiring::connect(const End& from, const End& to, const SourceLocation& where) {
  if (from.component && to.component) {
    const auto* a = state(from).info;
    const auto* b = state(to).info;
    if (a && b && a->domain != b->domain)
      throw ModelError(where, "connect '" + from.component->id() + "." + from.port + "' (" +
                                  port_domain_name(a->domain) + ") to '" + to.component->id() + "." + to.port + "' (" +
                                  port_domain_name(b->domain) + "): the ports carry different motions");
  }
  connections_.push_back({from, to, where});
}

// The end type of a connection end: a component port's as resolved so far; for a plain element
// its kind (Sf, I set the velocity; Se, C the force), for a junction what is bonded to it already or
// will be (`pending` bonds, plain-to-plain connections).
std::optional<PortEnd> Wiring::end_of(const End& e, const BondGraph& graph,
                                      const std::vector<ElementPair>& pending) const {
  if (e.component) {
    const auto it = ports_.find({e.component, e.port});
    return it == ports_.end() ? std::nullopt : it->second.end;
  }
  const auto index = graph.find(e.element);
  if (!index) return std::nullopt;
  const auto by_kind = [](ElementKind k) -> std::optional<PortEnd> {
    if (k == ElementKind::Sf || k == ElementKind::I || k == ElementKind::IField) return PortEnd::MassLike;
    if (k == ElementKind::Se || k == ElementKind::C || k == ElementKind::CField) return PortEnd::SpringLike;
    return std::nullopt;
  };
  const ElementKind kind = graph.element(*index).kind;
  if (kind != ElementKind::One && kind != ElementKind::Zero) return by_kind(kind);
  // A 1-junction with an inertia or flow source on it sets the velocity; a 0-junction with a
  // spring or effort source on it sets the force.
  const PortEnd wanted = kind == ElementKind::One ? PortEnd::MassLike : PortEnd::SpringLike;
  for (const auto b : graph.bonds_of(*index)) {
    const auto& bond = graph.bond(b);
    const std::size_t other = bond.from == *index ? bond.to : bond.from;
    if (by_kind(graph.element(other).kind) == wanted) return wanted;
  }
  const auto neighbour_sets = [&](const std::string& a, const std::string& b) {
    const std::string* other = a == e.element ? &b : b == e.element ? &a : nullptr;
    if (!other) return false;
    const auto i = graph.find(*other);
    return i && by_kind(graph.element(*i).kind) == wanted;
  };
  for (const auto& [a, b] : pending)
    if (neighbour_sets(a, b)) return wanted;
  for (const auto& c : connections_)
    if (!c.from.component && !c.to.component && neighbour_sets(c.from.element, c.to.element)) return wanted;
  return std::nullopt;
}

namespace {
// A model's own element (not a component's) that carries one motion on all its bonds: junctions and
// one-ports. TF, GY and fields may join different domains (a radius turns rotation into sliding).
std::optional<std::size_t> one_motion_element(const BondGraph& graph, const std::string& id) {
  const auto index = graph.find(id);
  if (!index) return std::nullopt;
  const Element& e = graph.element(*index);
  if (!e.origin.empty() || is_two_port(e.kind) || e.kind == ElementKind::CField || e.kind == ElementKind::IField ||
      e.kind == ElementKind::RField)
    return std::nullopt;
  return index;
}
}  // namespace

void Wiring::check_domains_at_plain_elements(const BondGraph& graph, const std::vector<ElementPair>& pending) const {
  // Bonds not in the graph yet: the model's raw <bond>s and its plain-to-plain connections.
  std::map<std::string, std::vector<std::string>> later;
  const auto join = [&later](const std::string& a, const std::string& b) {
    later[a].push_back(b);
    later[b].push_back(a);
  };
  for (const auto& [a, b] : pending) join(a, b);
  for (const auto& c : connections_)
    if (!c.from.component && !c.to.component) join(c.from.element, c.to.element);
  // The first component port met on each group of plain elements that carry one motion.
  struct FirstPort {
    const Connection* connection;
    const End* port;
    std::string element;
  };
  std::map<std::string, std::size_t> group_of;
  std::vector<FirstPort> first;
  const auto group = [&](const std::string& start) -> std::optional<std::size_t> {
    if (const auto it = group_of.find(start); it != group_of.end()) return it->second;
    if (!one_motion_element(graph, start)) return std::nullopt;
    const std::size_t g = first.size();
    first.push_back({nullptr, nullptr, {}});
    std::vector<std::string> todo{start};
    group_of[start] = g;
    while (!todo.empty()) {
      const std::string id = todo.back();
      todo.pop_back();
      std::vector<std::string> next;
      for (const auto b : graph.bonds_of(*graph.find(id))) {
        const auto& bond = graph.bond(b);
        next.push_back(graph.element(bond.from).id == id ? graph.element(bond.to).id : graph.element(bond.from).id);
      }
      if (const auto it = later.find(id); it != later.end())
        next.insert(next.end(), it->second.begin(), it->second.end());
      for (const auto& n : next)
        if (!group_of.count(n) && one_motion_element(graph, n)) {
          group_of[n] = g;
          todo.push_back(n);
        }
    }
    return g;
  };
  for (const auto& c : connections_) {
    if (!c.from.component == !c.to.component) continue;
    const End& port = c.from.component ? c.from : c.to;
    const End& plain = c.from.component ? c.to : c.from;
    const auto* info =
        ports_.count({port.component, port.port}) ? ports_.at({port.component, port.port}).info : nullptr;
    const auto g = group(plain.element);
    if (!info || !g) continue;
    FirstPort& seen = first[*g];
    if (!seen.port) {
      seen = {&c, &port, plain.element};
      continue;
    }
    const PortInfo* seen_info = ports_.at({seen.port->component, seen.port->port}).info;
    if (seen_info->domain == info->domain) continue;
    const bool same = seen.element == plain.element;
    const std::string where_elements = same ? "element '" + plain.element + "' already carries"
                                            : "elements '" + seen.element + "' and '" + plain.element +
                                                  "' (joined by bonds through junctions) already carry";
    throw ModelError(c.where, "connect '" + port.component->id() + "." + port.port + "' (" +
                                  port_domain_name(info->domain) + ") to '" + plain.element + "': " + where_elements +
                                  " the " + port_domain_name(seen_info->domain) + " motion of '" +
                                  seen.port->component->id() + "." + seen.port->port + "' (connected at " +
                                  seen.connection->where.str() +
                                  "); one junction carries one motion: put a TF or GY between them to convert");
  }
}

void Wiring::resolve(const BondGraph& graph, const std::vector<ElementPair>& pending_bonds) {
  check_domains_at_plain_elements(graph, pending_bonds);
  const auto settle = [&] {
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& c : connections_)
        for (const auto* side : {&c.from, &c.to}) {
          const End& self = *side;
          const End& other = side == &c.from ? c.to : c.from;
          if (!self.component) continue;
          auto& st = state(self);
          if (st.end || !st.info || st.info->end != PortEnd::Either) continue;
          if (const auto e = end_of(other, graph, pending_bonds)) {
            st.end = opposite(*e);
            changed = true;
          }
        }
    }
  };
  settle();
  // Either against Either (rod end to rod end): the `from` end keeps the mass.
  for (const auto& c : connections_) {
    if (!c.from.component || !c.to.component) continue;
    auto &a = state(c.from), &b = state(c.to);
    if (a.end || b.end || !a.info || !b.info || a.info->end != PortEnd::Either || b.info->end != PortEnd::Either)
      continue;
    a.end = PortEnd::MassLike;
    settle();
  }
  for (auto& [key, st] : ports_)
    if (!st.end && st.info && st.info->end == PortEnd::Either) st.end = PortEnd::MassLike;
  for (const auto& c : connections_) {
    if (!c.from.component || !c.to.component) continue;
    const auto &a = state(c.from), &b = state(c.to);
    if (!a.info || a.info->domain != PortDomain::Axial || !a.end || !b.end || *a.end != *b.end) continue;
    const bool mass = *a.end == PortEnd::MassLike;
    throw ModelError(c.where, "connect '" + c.from.component->id() + "." + c.from.port + "' to '" +
                                  c.to.component->id() + "." + c.to.port + "': both ends are " + port_end_name(*a.end) +
                                  (mass ? " (two inertias on one velocity): make one a spring-type end (AxialRod "
                                          "top_end/bottom_end = 1, or leave them out) or put a ShockSub between them"
                                        : " (both set the force, nothing carries mass between them): put a mass-like "
                                          "end between them (an AxialRod end, a HoistingSpring with mass)"));
  }
  // Initial displacements: ask every component end with what its context says so far, until
  // nothing changes (a chain of rods passes a value along in any connection order).
  for (std::size_t pass = 0; pass <= connections_.size() + 1; ++pass) {
    bool changed = false;
    for (const auto& c : connections_)
      for (const auto* side : {&c.from, &c.to}) {
        if (!side->component) continue;
        const auto value = side->component->initial_displacement(side->port, make_context(*side->component, nullptr));
        auto& slot = displacement_[{side->component, side->port}];
        if (value != slot) {
          slot = value;
          changed = true;
        }
      }
    if (!changed) break;
  }
}

BuildContext Wiring::make_context(const Component& component, BondGraph* graph) const {
  BuildContext ctx;
  ctx.graph_ = graph;
  for (const auto& c : connections_)
    for (const auto* side : {&c.from, &c.to}) {
      if (side->component != &component) continue;
      const End& other = side == &c.from ? c.to : c.from;
      Peer peer;
      peer.element = other.element;
      peer.component = other.component;
      peer.port = other.port;
      if (other.component) {
        if (const auto it = ports_.find({other.component, other.port}); it != ports_.end()) peer.end = it->second.end;
        if (const auto it = displacement_.find({other.component, other.port}); it != displacement_.end())
          peer.initial_displacement = it->second;
      }
      ctx.peers_[side->port].push_back(std::move(peer));
    }
  for (const auto& [key, st] : ports_)
    if (key.first == &component && st.end) ctx.ends_[key.second] = *st.end;
  return ctx;
}

BuildContext Wiring::context(const Component& component, BondGraph& graph) const {
  return make_context(component, &graph);
}

// ---- registry -----------------------------------------------------------------------------------

const ComponentInfo* find_component(const std::string& type) {
  const auto* t = find_type(type);
  return t ? &t->info : nullptr;
}

std::vector<const ComponentInfo*> all_components() {
  std::vector<const ComponentInfo*> out;
  for (const auto& e : builtin_component_types()) out.push_back(&e.info);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->type < b->type; });
  return out;
}

std::optional<std::string> output_unit(const ComponentInfo& info, const std::string& output) {
  for (const auto& o : info.outputs)
    if (matches_pattern(o.name, output)) return o.unit;
  return std::nullopt;
}

std::unique_ptr<Component> create_component(const std::string& type, const std::string& id, const SourceLocation& where,
                                            const std::map<std::string, RawParameter>& raw,
                                            std::vector<PointSpec> points, std::vector<ChildSpec> children) {
  const ComponentType* entry = find_type(type);
  if (!entry) {
    std::vector<std::string> types;
    for (const auto* info : all_components()) types.push_back(info->type);
    throw ModelError(where, "unknown component type '" + type + "' (types: " + join_names(types) + ", model)");
  }
  const auto& info = entry->info;
  ComponentArgs args;
  args.type = type;
  args.id = id;
  args.where = where;
  for (const auto& entry_kv : raw) {
    const std::string& name = entry_kv.first;
    const auto& value = entry_kv.second;
    const auto it =
        std::find_if(info.parameters.begin(), info.parameters.end(), [&](const auto& p) { return p.name == name; });
    if (it == info.parameters.end()) {
      std::vector<std::string> names;
      for (const auto& p : info.parameters) names.push_back(p.name);
      throw ModelError(value.where, "component '" + id + "' (" + type + "): unknown parameter '" + name +
                                        "' (parameters: " + join_names(names) + ")");
    }
  }
  for (const auto& p : info.parameters) {
    const auto it = raw.find(p.name);
    const SourceLocation& loc = it != raw.end() ? it->second.where : where;
    double v;
    if (it != raw.end()) v = it->second.value;
    else if (p.default_value) v = *p.default_value;
    else if (p.optional) continue;
    else
      throw ModelError(where, "component '" + id + "' (" + type + "): missing required parameter '" + p.name + "' [" +
                                  p.unit + "]: " + p.description);
    const auto bad = [&](const std::string& rule) {
      throw ModelError(
          loc, "component '" + id + "' (" + type + "): parameter '" + p.name + "' = " + format_number(v) + " " + rule);
    };
    if (!std::isfinite(v)) bad("is not finite");
    if (p.integer && v != std::floor(v)) bad("must be a whole number");
    const std::string unit = p.unit == "1" ? std::string() : " " + p.unit;
    if (v < p.min || (p.min_exclusive && v == p.min))
      bad(std::string("must be ") + (p.min_exclusive ? "> " : ">= ") + format_number(p.min) + unit);
    if (v > p.max) bad("must be <= " + format_number(p.max) + unit);
    args.values[p.name] = v;
  }
  if (!info.accepts_points && !points.empty())
    throw ModelError(points.front().where, "component '" + id + "' (" + type + ") takes no <point> children");
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (points[i].name == points[j].name)
        throw ModelError(points[i].where, "component '" + id + "': duplicate point '" + points[i].name + "'");
  args.points = std::move(points);
  args.children = check_children(info, id, std::move(children));
  return entry->factory(args);
}

const ChildInfo* find_child(const ComponentInfo& info, const std::string& tag) {
  for (const auto& c : info.children)
    if (c.tag == tag) return &c;
  return nullptr;
}

std::string describe_component(const ComponentInfo& info) {
  std::ostringstream os;
  os << info.type << ": " << info.summary << "\n\nParameters:\n";
  std::size_t w = 4;
  for (const auto& p : info.parameters) w = std::max(w, p.name.size());
  for (const auto& p : info.parameters) {
    os << "  " << p.name << std::string(w - p.name.size() + 2, ' ') << "[" << p.unit << "]  ";
    os << (p.default_value ? "default " + format_number(*p.default_value)
                           : std::string(p.optional ? "optional" : "required"));
    os << ", range " << (p.min_exclusive ? "(" : "[") << (p.min <= -1e299 ? "-inf" : format_number(p.min)) << ", "
       << (p.max >= 1e299 ? "inf" : format_number(p.max)) << "]" << (p.integer ? ", integer" : "") << "\n      "
       << p.description << "\n";
  }
  os << "\nPorts:\n";
  for (const auto& p : info.ports) {
    os << "  " << p.name << " (" << port_domain_name(p.domain) << ", " << port_end_name(p.end) << ", "
       << (p.max_connections == 0   ? std::string("any number of connections")
           : p.max_connections == 1 ? std::string("one connection")
                                    : std::to_string(p.max_connections) + " connections")
       << "): " << p.description << "\n";
  }
  if (info.accepts_points) os << "  (each <point name=\"...\" x=\"...\"/> child adds a port of that name)\n";
  os << describe_children(info);
  os << "\nOutputs:\n";
  for (const auto& o : info.outputs) os << "  " << o.name << " [" << o.unit << "]: " << o.description << "\n";
  return os.str();
}

Element make_element(const std::string& id, ElementKind kind, const std::string& origin, const SourceLocation& where,
                     LawPtr law) {
  Element e;
  e.id = id;
  e.kind = kind;
  e.law = std::move(law);
  e.where = where;
  e.origin = origin;
  return e;
}

std::optional<std::size_t> numbered_name(const std::string& s, const std::string& prefix) {
  if (s.size() <= prefix.size() || s.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  std::size_t n = 0;
  for (std::size_t i = prefix.size(); i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9' || n > 100000) return std::nullopt;
    n = 10 * n + static_cast<std::size_t>(s[i] - '0');
  }
  if (n == 0) return std::nullopt;
  return n;
}

void DeliveredPowerOutput::bind(const ModelLayout& layout) {
  e_ = layout.effort_slot(element_);
  f_ = layout.flow_slot(element_);
  sign_ = -layout.inward_sign(element_);
}

void LinearStateOutput::bind(const ModelLayout& layout) {
  index_.clear();
  for (const auto& e : elements_) index_.push_back(layout.state_index(e));
}
double LinearStateOutput::value(const RunView& run) const {
  double s = 0.0;
  for (std::size_t k = 0; k < index_.size(); ++k) s += coefs_[k] * run.x[index_[k]];
  return s;
}

void BondVariableOutput::bind(const ModelLayout& layout) {
  e_ = layout.effort_slot(element_, port_);
  f_ = layout.flow_slot(element_, port_);
}
double BondVariableOutput::value(const RunView& run) const {
  switch (which_) {
    case Which::Effort: return coef_ * run.vars[e_];
    case Which::Flow: return coef_ * run.vars[f_];
    case Which::Power: return coef_ * run.vars[e_] * run.vars[f_];
  }
  return 0.0;
}

void StateFunctionOutput::bind(const ModelLayout& layout) {
  index_.clear();
  for (const auto& e : elements_) index_.push_back(layout.state_index(e));
  buffer_.assign(index_.size(), 0.0);
}
double StateFunctionOutput::value(const RunView& run) const {
  for (std::size_t k = 0; k < index_.size(); ++k) buffer_[k] = run.x[index_[k]];
  return fn_(run.t, buffer_);
}

namespace {

// A non-negative integer occupying all of `s`.
std::optional<std::size_t> chain_index(const std::string& s) {
  if (s.empty() || s.size() > 9) return std::nullopt;
  std::size_t v = 0;
  for (char ch : s) {
    if (ch < '0' || ch > '9') return std::nullopt;
    v = v * 10 + static_cast<std::size_t>(ch - '0');
  }
  return v;
}

}  // namespace

std::optional<std::size_t> lumped_chain_node(const std::string& name, std::size_t n, std::string& quantity) {
  const auto at = name.find('@');
  if (at != std::string::npos) {
    quantity = name.substr(0, at);
    return chain_index(name.substr(at + 1));
  }
  const auto dot = name.find('.');
  if (dot == std::string::npos) return std::nullopt;
  const std::string where = name.substr(0, dot);
  quantity = name.substr(dot + 1);
  if (where == "top") return 0;
  if (where == "bottom") return n;
  if (where.rfind("node", 0) == 0) return chain_index(where.substr(4));
  if (where.rfind("segment", 0) == 0) {
    quantity = "segment." + quantity;
    return chain_index(where.substr(7));
  }
  return std::nullopt;
}

}  // namespace drillbond::components
