#pragma once
// A drillstring component: a parameterised bond-graph fragment with named ports and outputs.
// Components are declarative (Drake style): one ComponentInfo table says what they take (parameters)
// and give (ports with domain and end type, outputs with unit); the registry validates parameters
// against it before the factory runs; Wiring checks connections against it; build() adds elements.
// Nothing in graph/ knows about components.
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "compiler/compiled_model.h"
#include "graph/bond_graph.h"

namespace drillbond::components {

struct ParameterInfo {
  std::string name;
  std::string unit;  // SI: "m", "Pa", "kg/m^3", "N", "1", "rpm" ...
  std::string description;
  std::optional<double> default_value;  // nullopt = required
  double min = -1e300, max = 1e300;     // allowed closed range
  bool min_exclusive = false;           // (min, max] instead of [min, max]
  bool integer = false;
  bool optional = false;  // with no default: may be left out, the component then decides (AxialRod top_end)
};

// What a port's connection carries.
enum class PortDomain { Lateral, Axial, Rotational };
// Which power variable a port sets on its connection (its causal character). A connection needs one
// of each: a mass-like port (its junction carries an inertia, so it sets the velocity) against a
// spring-like one (a spring, contact or force source there sets the force).
enum class PortEnd {
  MassLike,
  SpringLike,
  Either,        // resolved from what it is connected to (AxialRod ends); a parameter may fix it
  ByParameters,  // fixed by the component's parameters (HoistingSpring: mass-like when mass > 0)
};
const char* port_domain_name(PortDomain domain);  // "lateral", "axial", "rotational"
const char* port_end_name(PortEnd end);           // "mass-like", "spring-like", "either", "by parameters"

struct PortInfo {
  std::string name;  // "top"; "<point>" or "<point>.x" for the ports each <point> child adds
  PortDomain domain = PortDomain::Lateral;
  PortEnd end = PortEnd::SpringLike;
  std::string description;          // what effort/flow mean there and which way power flows
  std::size_t max_connections = 1;  // 0 = any number (their efforts add)
};

struct OutputInfo {
  // A name or a pattern: <point> stands for a point name, <n>, <j> and <k> for whole numbers
  // ("mode<n>.displacement", "frequency<n>", "<point>.x.velocity").
  std::string name;
  std::string unit;
  std::string description;
};

// A child element a component takes besides <point> (Bha: <section>, <stabilizer>, ...): its
// numeric attributes (units, defaults and ranges as parameters) and its text attributes.
struct ChildInfo {
  std::string tag;
  std::string description;
  std::vector<ParameterInfo> numbers;
  std::vector<std::pair<std::string, std::string>> texts;  // name, description (all optional)
};

// One such child as written, in file order: numbers converted to their declared units (defaults
// filled in and ranges checked by create_component), texts as written.
struct ChildSpec {
  std::string tag;
  SourceLocation where;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  bool has(const std::string& name) const { return numbers.count(name) || texts.count(name); }
};

// A valid configuration of a type, for its conformance test and as a documented example.
struct ComponentExample {
  std::map<std::string, double> parameters;            // the required ones at least
  std::vector<std::pair<std::string, double>> points;  // <point name x> children
};

struct ComponentInfo {
  std::string type;
  std::string summary;
  std::vector<ParameterInfo> parameters;
  std::vector<PortInfo> ports;
  std::vector<OutputInfo> outputs;
  bool accepts_points = false;      // takes <point name=".." x=".."/> children
  std::vector<ChildInfo> children;  // other child elements, in any order and number
  ComponentExample example;
  std::vector<ChildSpec> example_children;  // the example's other children (a Bha's <section>s)
};

struct PointSpec {
  std::string name;
  double x = 0.0;
  SourceLocation where;
};

// What a component is built from: validated parameter values (defaults filled in) and points.
struct ComponentArgs {
  std::string type;
  std::string id;
  SourceLocation where;
  std::map<std::string, double> values;  // every parameter, except optional ones left out
  std::vector<PointSpec> points;
  std::vector<ChildSpec> children;  // in file order
  double get(const std::string& name) const { return values.at(name); }
  std::optional<double> find(const std::string& name) const;  // for optional parameters
};

// A port as a connection sees it.
struct PortRef {
  std::string element;              // the element a connection bonds to
  std::string declared;             // the ComponentInfo::ports entry it is ("<point>" for a point port)
  std::optional<PortEnd> end = {};  // MassLike/SpringLike when parameters fix an Either/ByParameters port
};

class Component;

// One connection of a port, seen from the component that owns the port.
struct Peer {
  std::string element;                         // the element bonded to
  const Component* component = nullptr;        // nullptr: a plain model element
  std::string port;                            // the peer component's port
  std::optional<PortEnd> end;                  // MassLike/SpringLike as resolved; none for an unknown element
  std::optional<double> initial_displacement;  // what the peer starts at, if it says
};

// What build() sees: the graph to add to and, per port, the connections and the resolved end type.
class BuildContext {
 public:
  BuildContext() = default;  // nothing connected, no graph (for queries before assembly)
  BondGraph& graph() const;
  bool connected(const std::string& port) const { return peers_.count(port) > 0; }
  const std::vector<Peer>& peers(const std::string& port) const;
  // MassLike or SpringLike: the end type in effect (an unconnected Either port is mass-like).
  std::optional<PortEnd> end(const std::string& port) const;
  // The first connected peer's initial displacement at `port`.
  std::optional<double> peer_initial_displacement(const std::string& port) const;

 private:
  friend class Wiring;
  BondGraph* graph_ = nullptr;
  std::map<std::string, std::vector<Peer>> peers_;
  std::map<std::string, PortEnd> ends_;
};

// A support or contact reaction at a static state (`drillbond static`, docs/static-equilibrium.md): one
// row of its CSV. Outputs are evaluated at the static state; a null output leaves the column empty.
struct ReactionReport {
  std::string name;                             // "<id>" or "<id>.<point>"
  std::optional<double> position_m;             // along the component; nullopt: the position of what `port` connects to
  std::string port;                             // the port whose peer locates it (when position_m is nullopt)
  std::shared_ptr<OutputFunction> side_force;   // lateral force magnitude [N]
  std::shared_ptr<OutputFunction> axial_force;  // axial force [N] (hook load, WOB, sub force)
  std::shared_ptr<OutputFunction> displacement;  // penetration, stroke, hook displacement [m]
  std::string axial_meaning;                     // what axial_force is ("hook load variation", ...)
};

class Component {
 public:
  virtual ~Component() = default;
  const std::string& id() const { return id_; }
  const std::string& type() const { return type_; }
  const SourceLocation& where() const { return where_; }

  // The element a connection to `port` bonds to and the table entry it instantiates. Throws
  // ModelError (naming the component and its ports) for an unknown port. How often a port may be
  // connected, its domain and end type come from the table (Wiring checks them).
  virtual PortRef port(const std::string& port) const = 0;
  // Adds the component's elements (ids "<id>.<name>") to ctx.graph().
  virtual void build(const BuildContext& ctx) = 0;
  // An output by name (see ComponentInfo::outputs). Throws ModelError for an unknown name.
  virtual std::shared_ptr<OutputFunction> output(const std::string& name) const = 0;

  // Initial displacement at a port whose effort is a force (beam points, rod ends), for what is
  // connected there to start consistent. `ctx` holds what the peers said so far (a rod passes its
  // top peer's value through to its bottom).
  virtual std::optional<double> initial_displacement(const std::string& /*port*/, const BuildContext& /*ctx*/) const {
    return std::nullopt;
  }
  // Facts worth telling the user at build time ("axial load exceeds the Euler load: mode 1 unstable").
  virtual std::vector<std::string> notes() const { return {}; }
  // Support and contact reactions reported by `drillbond static` (default: none).
  virtual std::vector<ReactionReport> reactions() const { return {}; }
  // Position of a port along the component's axis [m] (beam points), for reactions of what connects there.
  virtual std::optional<double> port_position(const std::string& /*port*/) const { return std::nullopt; }

 protected:
  explicit Component(const ComponentArgs& args) : id_(args.id), type_(args.type), where_(args.where) {}
  [[noreturn]] void fail(const std::string& message) const;  // ModelError at where()
  [[noreturn]] void unknown_port(const std::string& port, const std::vector<std::string>& known) const;
  [[noreturn]] void unknown_output(const std::string& name, const std::vector<std::string>& known) const;

 private:
  std::string id_, type_;
  SourceLocation where_;
};

// Wires components together the way a model file does: each <connect> attaches two ends, then
// resolve() settles end types and initial displacements over all connections, and every component
// is built with its context. Connection bonds are the caller's (it knows where they were written).
class Wiring {
 public:
  struct End {
    Component* component = nullptr;  // nullptr: a plain element
    std::string port;
    std::string element;  // what the connection bonds to
  };
  // A component's port: checks that it exists and is not connected more often than its table
  // allows. Throws ModelError (at the component) otherwise.
  End attach(Component& component, const std::string& port);
  static End plain(const std::string& element) { return End{nullptr, "", element}; }
  // Both ends of one connection. Throws ModelError when two component ports cannot meet (axial
  // against lateral); `where` is the connection's location.
  void connect(const End& from, const End& to, const SourceLocation& where = {});
  // Refuses component ports of different domains on one plain element, or on plain elements joined by
  // bonds through junctions and one-ports (they carry one motion; a TF, GY or field may convert).
  // Resolves Either ports from their peers (a flow source, an inertia or a mass-like port makes
  // them spring-like; a force source or a spring-like port mass-like; rod end to rod end: the
  // `from` end mass-like), then initial displacements; refuses two axial ports of the same end
  // type. Plain elements are read from `graph` (their kind and what is bonded to them so far), with
  // `pending_bonds` (element id pairs the caller bonds only after the components are built, a model's
  // raw <bond>s) and plain-to-plain connections counted as bonded already.
  using ElementPair = std::pair<std::string, std::string>;
  void resolve(const BondGraph& graph, const std::vector<ElementPair>& pending_bonds = {});
  BuildContext context(const Component& component, BondGraph& graph) const;
  void build(Component& component, BondGraph& graph) const { component.build(context(component, graph)); }

 private:
  struct Connection {
    End from, to;
    SourceLocation where;
  };
  struct PortState {
    const PortInfo* info = nullptr;
    std::optional<PortEnd> end;  // concrete once known
    std::size_t count = 0;
  };
  PortState& state(const End& e);
  void check_domains_at_plain_elements(const BondGraph& graph, const std::vector<ElementPair>& pending) const;
  BuildContext make_context(const Component& component, BondGraph* graph) const;
  std::optional<PortEnd> end_of(const End& e, const BondGraph& graph, const std::vector<ElementPair>& pending) const;
  std::vector<Connection> connections_;
  std::map<std::pair<const Component*, std::string>, PortState> ports_;
  std::map<std::pair<const Component*, std::string>, std::optional<double>> displacement_;
};

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentArgs&)>;

// One registered type: its table and its factory (components/registry.cc lists them, one line
// each, so a static library cannot drop a component by dead-stripping).
struct ComponentType {
  ComponentInfo info;
  ComponentFactory factory;
};
// The entry of a component class T with a static `ComponentInfo info()` and a constructor from
// ComponentArgs.
template <class T>
ComponentType component_type() {
  return {T::info(), [](const ComponentArgs& a) -> std::unique_ptr<Component> { return std::make_unique<T>(a); }};
}
const std::vector<ComponentType>& builtin_component_types();  // registry.cc

const ComponentInfo* find_component(const std::string& type);
std::vector<const ComponentInfo*> all_components();  // sorted by type
// The unit of an output of a type, matched against its table's names and patterns; nullopt if none
// matches.
std::optional<std::string> output_unit(const ComponentInfo& info, const std::string& output);
// The table entry of a port by its declared name ("<point>.x"); nullptr if none.
const PortInfo* find_port_info(const ComponentInfo& info, const std::string& declared);

// Validates `raw` (attribute name -> value, with its location) against the type's parameter table,
// fills defaults, and runs the factory. Errors name the component id, the parameter and the rule.
struct RawParameter {
  double value;
  SourceLocation where;
};
std::unique_ptr<Component> create_component(const std::string& type, const std::string& id, const SourceLocation& where,
                                            const std::map<std::string, RawParameter>& raw,
                                            std::vector<PointSpec> points, std::vector<ChildSpec> children = {});
// The child description of `tag` for that type, or nullptr.
const ChildInfo* find_child(const ComponentInfo& info, const std::string& tag);

// The parameter table of one type as text (for `drillbond components TYPE`).
std::string describe_component(const ComponentInfo& info);

// Helpers shared by components' build() and descriptions.
// A number as text for messages and equation listings (graph/law.h; 6 significant digits unless asked).
using drillbond::format_number;
// One element of a component's fragment; storage elements start at zero state.
Element make_element(const std::string& id, ElementKind kind, const std::string& origin, const SourceLocation& where,
                     LawPtr law = nullptr);

// "mode12" -> 12 for prefix "mode"; nullopt unless the rest is a positive integer (<= 1e6).
std::optional<std::size_t> numbered_name(const std::string& s, const std::string& prefix);

inline constexpr double kPi = std::numbers::pi;

// Output helpers shared by components: a linear combination of states, and a function of states.
class LinearStateOutput final : public OutputFunction {
 public:
  // value = sum_k coef_k * x[state of element_k]
  LinearStateOutput(std::vector<std::string> elements, std::vector<double> coefs)
      : elements_(std::move(elements)), coefs_(std::move(coefs)) {}
  void bind(const ModelLayout& layout) override;
  double value(const RunView& run) const override;

 private:
  std::vector<std::string> elements_;
  std::vector<double> coefs_;
  std::vector<std::size_t> index_;
};

// value = coef * vars[effort or flow slot of an element's bond] (e.g. the force in a contact).
class BondVariableOutput final : public OutputFunction {
 public:
  enum class Which { Effort, Flow, Power };
  BondVariableOutput(std::string element, Which which, double coef = 1.0, std::size_t port = 0)
      : element_(std::move(element)), which_(which), coef_(coef), port_(port) {}
  void bind(const ModelLayout& layout) override;
  double value(const RunView& run) const override;

 private:
  std::string element_;
  Which which_;
  double coef_;
  std::size_t port_;
  std::size_t e_ = 0, f_ = 0;
};

// value = fn(t, x[states...]) for outputs that are nonlinear in states (penetration, in_contact).
class StateFunctionOutput final : public OutputFunction {
 public:
  using Fn = std::function<double(double t, const std::vector<double>& states)>;
  StateFunctionOutput(std::vector<std::string> elements, Fn fn) : elements_(std::move(elements)), fn_(std::move(fn)) {}
  void bind(const ModelLayout& layout) override;
  double value(const RunView& run) const override;

 private:
  std::vector<std::string> elements_;
  Fn fn_;
  std::vector<std::size_t> index_;
  mutable std::vector<double> buffer_;
};

// value = a constant fixed at build time (a modal frequency, a participation factor).
class ConstantOutput final : public OutputFunction {
 public:
  explicit ConstantOutput(double v) : v_(v) {}
  void bind(const ModelLayout&) override {}
  double value(const RunView&) const override { return v_; }

 private:
  double v_;
};

// Power a source element delivers into what it is connected to: -inward * e * f (positive = delivered).
class DeliveredPowerOutput final : public OutputFunction {
 public:
  explicit DeliveredPowerOutput(std::string element) : element_(std::move(element)) {}
  void bind(const ModelLayout& layout) override;
  double value(const RunView& run) const override { return sign_ * run.vars[e_] * run.vars[f_]; }

 private:
  std::string element_;
  std::size_t e_ = 0, f_ = 0;
  double sign_ = 1.0;
};

// Node of a lumped chain of n segments named by an output: "top" -> 0, "bottom" -> n, "node<j>" -> j,
// "segment<k>" -> k (quantity prefixed "segment."), "<quantity>@<j>" -> j; the rest of the name after
// '.' goes to `quantity`. AxialRod and TorsionalRod name their outputs this way.
std::optional<std::size_t> lumped_chain_node(const std::string& name, std::size_t n, std::string& quantity);

}  // namespace drillbond::components
