#include "components/bha.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "components/bha_analysis.h"
#include "components/modal_torque.h"
#include "components/radial_contact.h"

namespace drillbond::components {

namespace {

// Largest dense FE problem the Bha builds (2 DOF per node), as MultiSpanBha.
constexpr double kMaxBhaDof = 4000;
// An explicit position may differ from the one the lengths give by this much (rounding of field units).
constexpr double kPositionTolerance = 1e-3;
const double kUnset = std::numeric_limits<double>::quiet_NaN();

// value = fn(t, states), states as (element, port), for one-port C's and field ports alike.
class BhaStateOutput final : public OutputFunction {
 public:
  BhaStateOutput(std::vector<std::pair<std::string, std::size_t>> refs, StateFunctionOutput::Fn fn)
      : refs_(std::move(refs)), fn_(std::move(fn)) {}
  void bind(const ModelLayout& l) override {
    index_.clear();
    for (const auto& [e, p] : refs_) index_.push_back(l.state_index(e, p));
    buf_.assign(index_.size(), 0.0);
  }
  double value(const RunView& r) const override {
    for (std::size_t k = 0; k < index_.size(); ++k) buf_[k] = r.x[index_[k]];
    return fn_(r.t, buf_);
  }

 private:
  std::vector<std::pair<std::string, std::size_t>> refs_;
  StateFunctionOutput::Fn fn_;
  std::vector<std::size_t> index_;
  mutable std::vector<double> buf_;
};

// value = coef * sum of the third efforts (the friction torques) of the blade friction fields.
class BhaBladeTorqueSum final : public OutputFunction {
 public:
  BhaBladeTorqueSum(std::vector<std::string> fields, double coef) : fields_(std::move(fields)), coef_(coef) {}
  void bind(const ModelLayout& l) override {
    slots_.clear();
    for (const auto& f : fields_) slots_.push_back(l.effort_slot(f, 2));
  }
  double value(const RunView& r) const override {
    double sum = 0;
    for (const auto s : slots_) sum += r.vars[s];
    return coef_ * sum;
  }

 private:
  std::vector<std::string> fields_;
  double coef_;
  std::vector<std::size_t> slots_;
};

// One-plane wall contact of a stabilizer: e = K pos(|x| - c)^e sign(x); event |x| - c.
class BhaPlaneContactLaw final : public Law {
 public:
  BhaPlaneContactLaw(double clearance, double stiffness, double exponent)
      : Law(1, 1), c_(clearance), K_(stiffness), e_(exponent) {}
  double force(double x) const {
    const double d = std::fabs(x) - c_;
    return d > 0 ? K_ * std::pow(d, e_) : 0.0;
  }
  void evaluate(const double* in, double* out, const LawContext&) const override {
    out[0] = in[0] >= 0 ? force(in[0]) : -force(in[0]);
  }
  double stored_energy(const double* in, const LawContext&) const override {
    const double d = std::fabs(in[0]) - c_;
    return d > 0 ? K_ / (e_ + 1) * std::pow(d, e_ + 1) : 0.0;
  }
  std::size_t event_count() const override { return 1; }
  void event_functions(const double* in, double* g, const LawContext&) const override { g[0] = std::fabs(in[0]) - c_; }
  std::string describe(const std::vector<std::string>& n) const override {
    const std::string x = n.empty() ? "q" : n[0];
    return format_number(K_) + " * pos(abs(" + x + ") - " + format_number(c_) + ")^" + format_number(e_) + " * sign(" +
           x + ")";
  }

 private:
  double c_, K_, e_;
};

fe::EndCondition bha_end_condition(const ChildSpec& c, const std::string& who) {
  const auto it = c.texts.find("condition");
  if (it == c.texts.end() || it->second == "pinned") return fe::EndCondition::Pinned;
  if (it->second == "fixed") return fe::EndCondition::Fixed;
  if (it->second == "free") return fe::EndCondition::Free;
  throw ModelError(c.where, who + "<" + c.tag + "> condition must be pinned, fixed or free (got '" + it->second + "')");
}

bool bha_flag(const ChildSpec& c, const std::string& name, bool fallback, const std::string& who) {
  const auto it = c.texts.find(name);
  if (it == c.texts.end()) return fallback;
  if (it->second == "true") return true;
  if (it->second == "false") return false;
  throw ModelError(c.where, who + "<" + c.tag + "> " + name + " must be true or false (got '" + it->second + "')");
}

double bha_number(const ChildSpec& c, const std::string& name) {
  const auto it = c.numbers.find(name);
  return it == c.numbers.end() ? kUnset : it->second;
}

}  // namespace

const BhaLayout::Section& BhaLayout::section_at(double s) const {
  for (const auto& sec : sections)
    if (s < sec.top()) return sec;
  return sections.back();
}

Bha::Bha(const ComponentArgs& a) : Component(a) {
  const std::string who = "component '" + a.id + "': ";
  loads_.wob = a.get("wob");
  loads_.mud_density = a.get("mud_density");
  loads_.inclination = a.get("inclination") * kPi / 180.0;
  loads_.include_weight = a.get("include_weight") != 0.0;
  planes_ = static_cast<std::size_t>(a.get("planes"));
  n_modes_ = static_cast<std::size_t>(a.get("modes"));
  zeta_ = a.get("damping_ratio");
  contact_stiffness_ = a.get("contact_stiffness");
  contact_exponent_ = a.get("contact_exponent");
  omega_ = a.get("rpm") * 2.0 * kPi / 60.0;
  friction_velocity_ = a.get("friction_velocity");
  bit_force_ = a.get("bit_force");
  torque_ = a.get("torque");
  if (torque_ != 0.0 && planes_ != 2)
    fail("torque = " + format_number(torque_) + " N*m couples the two lateral planes: it needs planes = 2");
  initial_mode_ = static_cast<std::size_t>(a.get("initial_mode"));
  eta0_ = a.get("initial_amplitude");
  eta_dot0_y_ = a.get("initial_velocity_y");
  bit_force_order_ = a.get("bit_force_order");
  const double Ca = a.get("added_mass_coefficient");
  layout_.hole_diameter = a.get("hole_diameter");

  // The tool list, from the bit up.
  double at = 0;
  std::vector<std::string> names;
  const auto name_of = [&](const ChildSpec& c, const std::string& fallback) {
    const auto it = c.texts.find("name");
    const std::string n = it == c.texts.end() ? fallback : it->second;
    if (n.empty() || n.find('.') != std::string::npos || numbered_name(n, "mode") || numbered_name(n, "frequency"))
      throw ModelError(c.where, who + "<" + c.tag + "> name '" + n +
                                    "' must be non-empty, contain no '.', and not be 'mode<n>' or 'frequency<n>'");
    if (std::find(names.begin(), names.end(), n) != names.end())
      throw ModelError(c.where, who + "two items are named '" + n + "'");
    names.push_back(n);
    return n;
  };
  const auto check_position = [&](const ChildSpec& c, const std::string& name) {
    const double p = bha_number(c, "position");
    if (!std::isnan(p) && std::fabs(p - at) > kPositionTolerance)
      throw ModelError(c.where, who + "<" + c.tag + "> '" + name + "' has position = " + format_number(p) +
                                    " m but the items below it end at " + format_number(at) + " m from the bit");
  };
  bool top_seen = false;
  for (std::size_t i = 0; i < a.children.size(); ++i) {
    const ChildSpec& c = a.children[i];
    if (top_seen) throw ModelError(c.where, who + "<" + c.tag + "> after <top>: <top> closes the list");
    if (c.tag == "bit") {
      if (i != 0) throw ModelError(c.where, who + "<bit> must be the first item (the list runs from the bit up)");
      layout_.bit = bha_end_condition(c, who);
      const double d = bha_number(c, "diameter");
      if (!std::isnan(d)) layout_.bit_diameter = d;
    } else if (c.tag == "top") {
      layout_.top = bha_end_condition(c, who);
      top_seen = true;
    } else if (c.tag == "section") {
      BhaLayout::Section s;
      s.name = name_of(c, "section" + std::to_string(layout_.sections.size() + 1));
      check_position(c, s.name);
      s.bottom = at;
      s.length = c.numbers.at("length");
      s.outer_diameter = c.numbers.at("outer_diameter");
      s.inner_diameter = c.numbers.at("inner_diameter");
      s.youngs_modulus = c.numbers.at("youngs_modulus");
      s.density = c.numbers.at("density");
      s.connection_mass = c.numbers.at("connection_mass");
      s.unbalance = c.numbers.at("unbalance");
      if (s.inner_diameter >= s.outer_diameter)
        throw ModelError(c.where,
                         who + "<section> '" + s.name + "': inner_diameter = " + format_number(s.inner_diameter) +
                             " m must be smaller than outer_diameter = " + format_number(s.outer_diameter) + " m");
      s.beam = fe::tube_section(s.length, s.youngs_modulus, s.density, s.outer_diameter, s.inner_diameter,
                                loads_.mud_density, Ca);
      at += s.length;
      layout_.sections.push_back(s);
    } else if (c.tag == "stabilizer") {
      BhaLayout::Stabilizer st;
      st.name = name_of(c, "stabilizer" + std::to_string(layout_.stabilizers.size() + 1));
      check_position(c, st.name);
      st.position = at;
      st.pinned = bha_flag(c, "pinned", true, who);
      st.blade_diameter = bha_number(c, "blade_diameter");
      st.blade_length = c.numbers.at("blade_length");
      st.friction = c.numbers.at("friction");
      if (st.friction > 0 && (st.pinned || planes_ != 2))
        throw ModelError(c.where,
                         who + "<stabilizer> '" + st.name + "': friction = " + format_number(st.friction) +
                             " acts on a wall contact in two planes: it needs pinned=\"false\" and planes = 2");
      if (st.blade_length > 0) {
        const double lo = st.position - 0.5 * st.blade_length;
        const double below = layout_.stabilizers.empty() ? 0.0 : layout_.stabilizers.back().contacts().back().second;
        if (!(lo > below))
          throw ModelError(c.where, who + "<stabilizer> '" + st.name + "': blade_length " +
                                        format_number(st.blade_length) + " m reaches below " +
                                        (layout_.stabilizers.empty() ? "the bit" : "the stabilizer below it") +
                                        " (the blade is centred on the position)");
      }
      if (layout_.sections.empty())
        throw ModelError(c.where, who + "<stabilizer> '" + st.name +
                                      "' is at the bit: put the section below it (bit sub, motor) first, or set "
                                      "<bit condition>");
      layout_.stabilizers.push_back(st);
    } else if (c.tag == "mass") {
      BhaLayout::Mass m;
      m.name = name_of(c, "mass" + std::to_string(layout_.masses.size() + 1));
      check_position(c, m.name);
      m.position = at;
      m.mass = c.numbers.at("mass");
      m.rotary_inertia = c.numbers.at("inertia");
      m.unbalance = c.numbers.at("unbalance");
      layout_.masses.push_back(m);
    }
  }
  if (layout_.sections.empty()) fail("has no <section>: a BHA needs at least one tubular section");
  const double L = layout_.length();
  if (layout_.hole_diameter == 0) layout_.hole_diameter = layout_.bit_diameter;
  for (auto& st : layout_.stabilizers) {
    if (st.contacts().back().second >= L - 1e-9 * L)
      fail("stabilizer '" + st.name + "' is at the top of the BHA: put a section above it, or set <top condition>");
    if (std::isnan(st.blade_diameter)) st.blade_diameter = layout_.hole_diameter;
    st.clearance = 0.5 * (layout_.hole_diameter - st.blade_diameter);
    if (!st.pinned) {
      if (!(layout_.hole_diameter > 0))
        fail("stabilizer '" + st.name +
             "' is a wall contact (pinned=\"false\"): give hole_diameter or <bit diameter> for its clearance");
      if (st.clearance < 0)
        fail("stabilizer '" + st.name + "': blade_diameter " + format_number(st.blade_diameter) +
             " m is larger than the hole " + format_number(layout_.hole_diameter) +
             " m; an over-gauge stabilizer is a pin: set pinned=\"true\"");
    }
  }
  for (const auto& s : layout_.sections)
    if (layout_.hole_diameter > 0 && s.outer_diameter >= layout_.hole_diameter)
      fail("section '" + s.name + "' (outer_diameter " + format_number(s.outer_diameter) +
           " m) does not fit in the hole (" + format_number(layout_.hole_diameter) + " m)");

  // The FE model.
  model_.sections.clear();
  for (const auto& s : layout_.sections) model_.sections.push_back(s.beam);
  for (const auto& st : layout_.stabilizers) {
    for (const auto& [name, s] : st.contacts()) (st.pinned ? model_.pinned_at : model_.nodes_at).push_back(s);
    if (!st.pinned) model_.nodes_at.push_back(st.position);
  }
  for (const auto& s : layout_.sections) {
    if (s.connection_mass > 0) model_.masses.push_back({s.top(), s.connection_mass, 0.0});
    if (s.unbalance > 0) model_.nodes_at.push_back(s.bottom + 0.5 * s.length);
  }
  for (const auto& m : layout_.masses) model_.masses.push_back({m.position, m.mass, m.rotary_inertia});
  model_.bit = layout_.bit;
  model_.top = layout_.top;
  model_.element_length = a.get("element_length");
  for (const auto& p : a.points) {
    const SourceLocation& loc = p.where.known() ? p.where : where();
    const std::string w = "component '" + id() + "': point '" + p.name + "'";
    if (!(p.x >= 0.0 && p.x <= L))
      throw ModelError(loc, w + " at x = " + format_number(p.x) + " m is outside the BHA [0, " + format_number(L) +
                                "] m (x from the bit)");
    if (p.name.empty() || p.name.find('.') != std::string::npos || numbered_name(p.name, "mode") ||
        numbered_name(p.name, "frequency") || std::find(names.begin(), names.end(), p.name) != names.end())
      throw ModelError(loc,
                       w + ": a point name must be non-empty, contain no '.', not be 'mode<n>' and not name an item");
    points_.push_back({p.name, p.x, {false, false}, false});
    model_.nodes_at.push_back(p.x);
  }
  for (const auto& st : layout_.stabilizers) {
    if (st.pinned) continue;
    points_.push_back({st.name, st.position, {true, planes_ == 2}, true});
    if (st.blade_length > 0)
      for (const auto& [name, s] : st.contacts()) points_.push_back({name, s, {true, planes_ == 2}, true});
  }
  if (loads_.include_weight || loads_.wob != 0.0) {
    const Bha* self = this;
    model_.axial_force = [self](double s) { return self->axial_force(s); };
  }
  const double dof = 2 * (std::ceil(L / model_.element_length) + static_cast<double>(model_.nodes_at.size()) + 8);
  if (dof > kMaxBhaDof)
    fail("element_length = " + format_number(model_.element_length) + " m over " + format_number(L) +
         " m gives about " + format_number(dof) + " degrees of freedom; the dense FE solve takes at most " +
         format_number(kMaxBhaDof) + ": raise element_length");
  try {
    beam_ = fe::solve_beam(model_, n_modes_);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  // The axial force closure points at this object; the model is only read while constructing.
  model_.axial_force = nullptr;
  if (beam_.size() < n_modes_)
    fail("modes = " + std::to_string(n_modes_) + " but the mesh has only " + std::to_string(beam_.size()) +
         " free degrees of freedom; lower element_length");
  for (std::size_t n = 1; n <= n_modes_; ++n) {
    const double m = beam_.modal_mass(n - 1), w2 = beam_.omega_squared(n - 1);
    m_.push_back(m);
    k_.push_back(m * w2);
    c_.push_back(2.0 * zeta_ * m * std::sqrt(std::fabs(w2)));
  }
  if (initial_mode_ > n_modes_ && (eta0_ != 0.0 || eta_dot0_y_ != 0.0))
    fail("initial_mode = " + std::to_string(initial_mode_) + " but only " + std::to_string(n_modes_) +
         " modes are kept");
  if (torque_ != 0.0) {
    double scale = 0;
    for (double k : k_) scale = std::max(scale, std::fabs(k));
    ModalTorque t = modal_torque(beam_, n_modes_, torque_, scale);
    torque_w_ = std::move(t.conservative);
    torque_s_ = std::move(t.end);
  }
  const BhaLayout* layout = &layout_;
  mud_drag_ = make_mud_drag_law(a, beam_, n_modes_, planes_,
                                [layout](double s) { return layout->section_at(s).outer_diameter; });
  if (a.get("axial_segments") > 0) {
    for (const auto& p : points_)
      if (AxialLateralCoupling::is_port(p.name))
        fail("'" + p.name +
             "' names a point or stabilizer, but 'top' and 'bottom' are the axial ports with "
             "axial_segments > 0: rename it");
    FeAxialInput in = read_axial_options(
        a, [this](std::size_t pl, std::size_t n) { return mode_junction(pl, n); }, field_element());
    in.beam = &beam_;
    in.axial_stiffness = [layout](double s) {
      const auto& sec = layout->section_at(s);
      return sec.youngs_modulus * sec.beam.area;
    };
    in.mass_per_length = [layout](double s) {
      const auto& sec = layout->section_at(s);
      return sec.density * sec.beam.area;
    };
    in.area = [layout](double s) { return layout->section_at(s).beam.area; };
    in.compression = [this](double s) { return -axial_force(s); };
    for (const auto& sec : layout_.sections) {
      in.breakpoints.push_back(sec.top());
      if (sec.connection_mass > 0) in.point_masses.emplace_back(sec.top(), sec.connection_mass);
    }
    for (const auto& m : layout_.masses) in.point_masses.emplace_back(m.position, m.mass);
    auto made = make_fe_axial_coupling(id(), where(), in);
    axial_.emplace(std::move(made.coupling));
    axial_geometric_ = std::move(made.geometric);
  }
}

double Bha::buoyed_weight_per_length(double s) const {
  const auto& sec = layout_.section_at(s);
  return (sec.density - loads_.mud_density) * fe::kGravity * sec.beam.area;
}

double Bha::axial_force(double s) const {
  double N = -loads_.wob;
  if (!loads_.include_weight) return N;
  // Buoyed weight of everything below s along the hole axis; lumped items are steel (7850 kg/m^3).
  double W = 0;
  for (const auto& sec : layout_.sections) {
    const double b = std::min(s, sec.top());
    if (b > sec.bottom) W += (sec.density - loads_.mud_density) * fe::kGravity * sec.beam.area * (b - sec.bottom);
    if (sec.connection_mass > 0 && sec.top() < s)
      W += sec.connection_mass * fe::kGravity * (1 - loads_.mud_density / sec.density);
  }
  for (const auto& m : layout_.masses)
    if (m.position < s) W += m.mass * fe::kGravity * (1 - loads_.mud_density / 7850.0);
  return N + W * std::cos(loads_.inclination);
}

double Bha::lateral_weight(double s) const {
  return loads_.include_weight ? buoyed_weight_per_length(s) * std::sin(loads_.inclination) : 0.0;
}

double Bha::shape(std::size_t n, double s) const {
  for (const auto& st : layout_.stabilizers)
    for (const auto& contact : st.contacts())
      if (st.pinned && std::fabs(s - contact.second) < 1e-12 * layout_.length()) return 0.0;
  const double v = beam_.shape(n - 1, s);
  return std::fabs(v) < 1e-12 ? 0.0 : v;
}

const Bha::Point* Bha::find_point(const std::string& name) const {
  for (const auto& p : points_)
    if (p.name == name) return &p;
  return nullptr;
}

std::optional<double> Bha::port_position(const std::string& port) const {
  for (const auto& p : points_)
    if (port == p.name + ".x" || port == p.name + ".y" || (planes_ == 1 && port == p.name)) return p.x;
  return std::nullopt;
}

bool Bha::blade_friction_output(const BhaLayout::Stabilizer* st, const std::string& output) const {
  if (!st || st->pinned || planes_ != 2) return false;
  return output == "friction_force" || (output == "friction_torque" && spin_connected_);
}

const BhaLayout::Stabilizer* Bha::find_stabilizer(const std::string& name) const {
  for (const auto& s : layout_.stabilizers)
    if (s.name == name) return &s;
  return nullptr;
}

PortRef Bha::port(const std::string& port) const {
  if (axial_ && AxialLateralCoupling::is_port(port)) return axial_->port(port);
  if (port == "spin") return PortRef{spin_junction(), "spin"};
  std::vector<std::string> names;
  for (const auto& p : points_) {
    if (p.internal) continue;
    for (std::size_t pl = 0; pl < planes_; ++pl) {
      const std::string full = p.name + (pl ? ".y" : ".x");
      names.push_back(full);
      if (port == full) return PortRef{id() + "." + full, pl ? "<point>.y" : "<point>.x"};
      if (planes_ == 1 && port == p.name) return PortRef{id() + "." + full, "<point>"};
    }
  }
  if (names.empty())
    fail("has no port '" + port +
         "': its ports are '<point>.x' / '<point>.y' for <point name x/> children, and it has none");
  unknown_port(port, names);
}

void Bha::build(const BuildContext& ctx) {
  BondGraph& g = ctx.graph();
  const auto element = [&](const std::string& eid, ElementKind kind, LawPtr law = nullptr,
                           std::vector<double> x0 = {}) {
    Element e = make_element(eid, kind, id(), where(), std::move(law));
    e.initial_state = std::move(x0);
    g.add_element(std::move(e));
  };
  const bool start = initial_mode_ <= n_modes_;
  for (std::size_t pl = 0; pl < planes_; ++pl)
    for (std::size_t n = 1; n <= n_modes_; ++n) {
      const double q0 = (start && pl == 0 && n == initial_mode_) ? eta0_ : 0.0;
      const double p0 = (start && pl == 1 && n == initial_mode_) ? m_[n - 1] * eta_dot0_y_ : 0.0;
      element(mode_junction(pl, n), ElementKind::One);
      element(mass_element(pl, n), ElementKind::I, std::make_shared<LinearLaw>(1.0 / m_[n - 1], true), {p0});
      g.add_bond(mode_junction(pl, n), mass_element(pl, n), where());
      if (!field_stiffness()) {
        element(stiffness_element(pl, n), ElementKind::C, std::make_shared<LinearLaw>(k_[n - 1]), {q0});
        g.add_bond(mode_junction(pl, n), stiffness_element(pl, n), where());
      }
      if (c_[n - 1] > 0) {
        const std::string r = mode_junction(pl, n) + ".damping";
        element(r, ElementKind::R, std::make_shared<LinearLaw>(c_[n - 1]));
        g.add_bond(mode_junction(pl, n), r, where());
      }
    }
  const ModalJunctions fields{id(), where(), planes_, n_modes_};
  if (field_stiffness()) {
    // With axial DOFs the prestress's geometric share is in K: the coupling field takes it away at t = 0.
    std::vector<double> q0(planes_ * n_modes_, 0.0);
    if (start) q0[initial_mode_ - 1] = eta0_;
    bind_modal_stiffness_field(g, fields, {k_, axial_geometric_, torque_w_, torque_s_, std::move(q0)});
  }
  bind_mud_drag_field(g, fields, mud_drag_);
  for (const auto& p : points_)
    for (std::size_t pl = 0; pl < planes_; ++pl) {
      const bool connected =
          ctx.connected(p.name + (pl ? ".y" : ".x")) || (planes_ == 1 && !p.internal && ctx.connected(p.name));
      if (!p.used[pl] && !connected) continue;
      const std::string base = id() + "." + p.name + (pl ? ".y" : ".x");
      element(base, ElementKind::One);
      element(base + ".sum", ElementKind::Zero);
      for (std::size_t n = 1; n <= n_modes_; ++n) {
        const std::string tf = base + ".tf" + std::to_string(n);
        element(tf, ElementKind::TF, std::make_shared<ConstantLaw>(shape(n, p.x)));
        g.add_bond(mode_junction(pl, n), tf, where());
        g.add_bond(tf, base + ".sum", where());
      }
      g.add_bond(base + ".sum", base, where());
    }
  spin_connected_ = ctx.connected("spin");
  if (spin_connected_) {
    element(spin_junction(), ElementKind::One);
    // Without blade friction nothing loads the rotation: a zero-torque R keeps the junction joined.
    if (std::none_of(layout_.stabilizers.begin(), layout_.stabilizers.end(),
                     [&](const auto& st) { return !st.pinned && st.friction > 0 && planes_ == 2; })) {
      element(spin_junction() + ".free", ElementKind::R, std::make_shared<LinearLaw>(0.0));
      g.add_bond(spin_junction(), spin_junction() + ".free", where());
    }
  }
  // Wall contacts of the contact stabilizers, on their own points.
  // A blade touches at both ends, each with half the stiffness.
  for (const auto& st : layout_.stabilizers) {
    if (st.pinned) continue;
    const auto contacts = st.contacts();
    const double K = contact_stiffness_ / static_cast<double>(contacts.size());
    for (const auto& contact : contacts) {
      const std::string wall = contact_element(contact.first), base = id() + "." + contact.first;
      // The wall's states are the contact point's displacement: they start where the modes put it.
      const double x0 = start ? shape(initial_mode_, contact.second) * eta0_ : 0.0;
      if (planes_ == 2) {
        element(wall, ElementKind::CField, std::make_shared<RadialContactLaw>(st.clearance, K, contact_exponent_),
                {x0, 0.0});
        g.add_bond(base + ".x", wall, where());
        g.add_bond(base + ".y", wall, where());
        // Coulomb friction of the blade on the wall against the sliding of its surface (radius
        // blade_diameter / 2, whirl + rotation), as RadialContact's.
        if (st.friction > 0) {
          const std::string fr = friction_element(contact.first);
          element(fr, ElementKind::RField,
                  std::make_shared<RadialFrictionLaw>(wall, RadialContactLaw(st.clearance, K, contact_exponent_),
                                                      st.friction, 0.5 * st.blade_diameter, omega_, friction_velocity_,
                                                      spin_connected_));
          g.add_bond(base + ".x", fr, where());
          g.add_bond(base + ".y", fr, where());
          if (spin_connected_) g.add_bond(spin_junction(), fr, where());  // the friction torque loads the rotation
        }
      } else {
        element(wall, ElementKind::C, std::make_shared<BhaPlaneContactLaw>(st.clearance, K, contact_exponent_), {x0});
        g.add_bond(base + ".x", wall, where());
      }
    }
  }
  if (axial_) axial_->build(ctx);
}

std::optional<double> Bha::initial_displacement(const std::string& port, const BuildContext& ctx) const {
  if (axial_ && AxialLateralCoupling::is_port(port)) return axial_->initial_displacement(port, ctx);
  for (const auto& p : points_) {
    if (p.internal) continue;
    if (port == p.name + ".x" || (planes_ == 1 && port == p.name))
      return initial_mode_ <= n_modes_ ? shape(initial_mode_, p.x) * eta0_ : 0.0;
    if (port == p.name + ".y") return 0.0;
  }
  return std::nullopt;
}

std::shared_ptr<OutputFunction> Bha::output(const std::string& name) const {
  if (axial_)
    if (auto out = axial_->output(name)) return out;
  const auto first = name.find('.');
  if (first != std::string::npos) {
    const std::string head = name.substr(0, first), rest = name.substr(first + 1);
    if (const Point* p = find_point(head)) {
      const auto lin = [&](std::size_t pl, bool velocity) -> std::shared_ptr<OutputFunction> {
        std::vector<std::pair<std::string, std::size_t>> refs;
        std::vector<double> coefs;
        for (std::size_t n = 1; n <= n_modes_; ++n) {
          refs.push_back(velocity ? std::pair<std::string, std::size_t>{mass_element(pl, n), 0}
                                  : displacement_state(pl, n));
          coefs.push_back(velocity ? shape(n, p->x) / m_[n - 1] : shape(n, p->x));
        }
        return std::make_shared<BhaStateOutput>(refs, [coefs](double, const std::vector<double>& x) {
          double v = 0;
          for (std::size_t k = 0; k < coefs.size(); ++k) v += coefs[k] * x[k];
          return v;
        });
      };
      for (std::size_t pl = 0; pl < planes_; ++pl) {
        const std::string axis = pl ? "y" : "x";
        if (rest == axis + ".displacement") return lin(pl, false);
        if (rest == axis + ".velocity") return lin(pl, true);
      }
      if (rest == "radial") {
        std::vector<std::pair<std::string, std::size_t>> refs;
        std::vector<double> phi;
        for (std::size_t pl = 0; pl < planes_; ++pl)
          for (std::size_t n = 1; n <= n_modes_; ++n) {
            refs.push_back(displacement_state(pl, n));
            phi.push_back(shape(n, p->x));
          }
        const std::size_t N = n_modes_;
        return std::make_shared<BhaStateOutput>(refs, [phi, N](double, const std::vector<double>& x) {
          double u = 0, v = 0;
          for (std::size_t k = 0; k < N; ++k) u += phi[k] * x[k];
          for (std::size_t k = N; k < phi.size(); ++k) v += phi[k] * x[k];
          return std::hypot(u, v);
        });
      }
      const auto* st = find_stabilizer(head);
      // The friction outputs exist by structure (a contact stabilizer, two planes; the torque with spin
      // connected), not by value: with friction 0 (a sweep that starts there) there is no field and they read 0.
      if (blade_friction_output(st, rest) && st->friction == 0) return std::make_shared<ConstantOutput>(0.0);
      if (blade_friction_output(st, rest) && spin_connected_) {
        // The friction fields' third efforts are the torques F_t r_b: their sum, or minus it over r_b
        // for the wall's tangential force on the blades along t.
        std::vector<std::string> fields;
        for (const auto& contact : st->contacts()) fields.push_back(friction_element(contact.first));
        return std::make_shared<BhaBladeTorqueSum>(fields, rest == "friction_torque" ? 1.0 : -2.0 / st->blade_diameter);
      }
      if (blade_friction_output(st, rest)) {
        // The wall's tangential force on the blades along t = (-y, x) / r, summed over the blade's contacts.
        std::vector<RadialFrictionLaw> laws;
        std::vector<std::pair<std::string, std::size_t>> refs;
        const auto contacts = st->contacts();
        const double K = contact_stiffness_ / static_cast<double>(contacts.size());
        for (const auto& contact : contacts) {
          laws.emplace_back(contact_element(contact.first), RadialContactLaw(st->clearance, K, contact_exponent_),
                            st->friction, 0.5 * st->blade_diameter, omega_, friction_velocity_);
          // Per contact: its (x, y), then the modal momenta, which give its velocity sum phi_n p_n / m_n.
          for (std::size_t pl = 0; pl < 2; ++pl) refs.emplace_back(contact_element(contact.first), pl);
          for (std::size_t pl = 0; pl < 2; ++pl)
            for (std::size_t n = 1; n <= n_modes_; ++n) refs.emplace_back(mass_element(pl, n), 0);
        }
        std::vector<std::vector<double>> phi_over_m;
        for (const auto& contact : contacts) {
          std::vector<double> c;
          for (std::size_t n = 1; n <= n_modes_; ++n) c.push_back(shape(n, contact.second) / m_[n - 1]);
          phi_over_m.push_back(std::move(c));
        }
        const std::size_t N = n_modes_;
        return std::make_shared<BhaStateOutput>(refs, [laws, phi_over_m, N](double, const std::vector<double>& x) {
          double sum = 0;
          const std::size_t stride = 2 + 2 * N;
          for (std::size_t k = 0; k < laws.size(); ++k) {
            const double* s = x.data() + k * stride;
            double v[2] = {0, 0};
            for (std::size_t pl = 0; pl < 2; ++pl)
              for (std::size_t n = 0; n < N; ++n) v[pl] += phi_over_m[k][n] * s[2 + pl * N + n];
            double e[2];
            laws[k].force(s[0], s[1], v[0], v[1], e);
            const double r = std::hypot(s[0], s[1]);
            if (r > 0) sum -= (-s[1] * e[0] + s[0] * e[1]) / r;  // e is the blade's force on the wall
          }
          return sum;
        });
      }
      if (st && !st->pinned && rest == "side_force") {
        const auto contacts = st->contacts();
        const double c = st->clearance, K = contact_stiffness_ / static_cast<double>(contacts.size());
        const double e = contact_exponent_;
        const std::size_t P = planes_;
        std::vector<std::pair<std::string, std::size_t>> refs;
        for (const auto& contact : contacts)
          for (std::size_t pl = 0; pl < P; ++pl) refs.emplace_back(contact_element(contact.first), pl);
        // The wall force summed over the blade's contacts (one, or its two ends).
        return std::make_shared<BhaStateOutput>(refs, [c, K, e, P](double, const std::vector<double>& x) {
          double sum = 0;
          for (std::size_t k = 0; k < x.size(); k += P) {
            const double d = std::hypot(x[k], P > 1 ? x[k + 1] : 0.0) - c;
            if (d > 0) sum += K * std::pow(d, e);
          }
          return sum;
        });
      }
    }
    if (const auto n = numbered_name(head, "mode"); n && *n <= n_modes_)
      for (std::size_t pl = 0; pl < planes_; ++pl)
        if (rest == std::string(pl ? "y" : "x") + ".displacement")
          return std::make_shared<BhaStateOutput>(
              std::vector<std::pair<std::string, std::size_t>>{displacement_state(pl, *n)},
              [](double, const std::vector<double>& x) { return x[0]; });
  }
  if (const auto n = numbered_name(name, "frequency"); n && *n <= n_modes_)
    return std::make_shared<ConstantOutput>(frequency(*n));
  if (name == "participation") return std::make_shared<ConstantOutput>(beam_.participation_sum(n_modes_));
  std::vector<std::string> known;
  for (const auto& p : points_) {
    for (std::size_t pl = 0; pl < planes_; ++pl) {
      known.push_back(p.name + (pl ? ".y" : ".x") + ".displacement");
      known.push_back(p.name + (pl ? ".y" : ".x") + ".velocity");
    }
    known.push_back(p.name + ".radial");
    if (p.internal) known.push_back(p.name + ".side_force");
    for (const char* friction : {"friction_force", "friction_torque"})
      if (blade_friction_output(find_stabilizer(p.name), friction)) known.push_back(p.name + "." + friction);
  }
  const std::string range = " (n = 1.." + std::to_string(n_modes_) + ")";
  known.push_back("mode<n>.x.displacement" + range);
  known.push_back("frequency<n>" + range);
  known.push_back("participation");
  if (axial_)
    for (const auto& o : AxialLateralCoupling::output_names(axial_->segments())) known.push_back(o);
  unknown_output(name, known);
}

std::vector<std::string> Bha::notes() const {
  std::vector<std::string> out;
  if (axial_) out = axial_->notes();
  std::string f = std::to_string(layout_.sections.size()) + " sections, " + std::to_string(layout_.stabilizers.size()) +
                  " stabilizers, " + std::to_string(layout_.masses.size()) + " lumped items over " +
                  format_number(layout_.length(), 4) + " m; lateral modes (FE, " +
                  std::to_string(beam_.element_count()) + " elements):";
  for (std::size_t n = 1; n <= n_modes_; ++n)
    f += (n > 1 ? "," : "") + std::string(" f") + std::to_string(n) + " = " + format_number(frequency(n), 4) + " Hz";
  out.push_back(f);
  // A rigid mode (free top over a pinned bit) is w^2 = 0 to rounding, not buckling.
  const double scale = std::fabs(beam_.omega_squared(n_modes_ - 1));
  for (std::size_t n = 1; n <= n_modes_; ++n)
    if (k_[n - 1] < 0 && std::fabs(beam_.omega_squared(n - 1)) > 1e-9 * scale) {
      out.push_back("mode " + std::to_string(n) +
                    " has negative modal stiffness: the axial compression buckles the BHA between its supports");
      break;
    }
  if (spin_connected_ && std::none_of(layout_.stabilizers.begin(), layout_.stabilizers.end(),
                                      [](const auto& st) { return !st.pinned && st.friction > 0; }))
    out.push_back("the spin port is connected but no contact stabilizer has friction: nothing loads the rotation");
  return out;
}

std::vector<ReactionReport> Bha::reactions() const {
  // The layout's own static solve (lateral weight, WOB, the wall as unilateral contacts): the bond
  // graph's state at rest carries no lateral load, so the rows are constants of the component.
  if (!(layout_.hole_diameter > 0)) return {};
  const BhaStatic s = bha_static(*this);
  std::vector<ReactionReport> out;
  for (const auto& r : s.reactions) {
    std::size_t node = 0;
    for (std::size_t i = 0; i < s.nodes.size(); ++i)
      if (std::fabs(s.nodes[i] - r.position) < std::fabs(s.nodes[node] - r.position)) node = i;
    ReactionReport rep;
    rep.name = id() + "." + r.name;
    rep.position_m = r.position;
    rep.side_force = std::make_shared<ConstantOutput>(r.side_force);
    // axial_force: effective tension there; displacement: lateral deflection toward the high side.
    rep.axial_force = std::make_shared<ConstantOutput>(s.axial_force[node]);
    rep.displacement = std::make_shared<ConstantOutput>(s.deflection[node]);
    rep.axial_meaning = r.wall.empty() ? "no load" : "from the " + r.wall + " side";
    if (r.to > r.position) rep.axial_meaning += ", wall contact up to " + format_number(r.to, 4) + " m";
    out.push_back(std::move(rep));
  }
  return out;
}

ComponentInfo Bha::info() {
  ComponentInfo info;
  info.type = "Bha";
  info.summary =
      "BHA as a tool list from the bit up (<bit>, <section>, <stabilizer>, <mass>, <top>): Hermite beam FE meshed by "
      "element_length, stabilizers as pins or wall contacts (with friction), WOB, buoyancy and inclination; 'modes' "
      "lateral modes per plane as a modal bond graph, optional mud drag and axial DOFs (axial_segments: ports 'top', "
      "'bottom'). Points and contact stabilizers add ports '<name>.x', '<name>.y'.";
  info.accepts_points = true;
  const double inf = 1e300;
  info.parameters = {
      {"planes", "1", "1 (x only) or 2 (x and y, identical stiffness)", 2.0, 1, 2, false, true},
      {"modes", "1", "lateral modes kept per plane in the bond graph", 6.0, 1, 200, false, true},
      {"wob", "N", "weight on bit (compression at the bit)", 0.0},
      {"mud_density", "kg/m^3", "mud density: buoyancy, added and internal mud mass", 0.0, 0, inf},
      {"include_weight", "1", "1: buoyed weight in the axial force and (inclined) as lateral load; 0: neither", 1.0, 0,
       1, false, true},
      {"inclination", "deg", "hole inclination from vertical; the lateral weight component acts on the low side", 0.0,
       0, 90},
      {"hole_diameter", "m", "hole diameter (0: the <bit> diameter)", 0.0, 0, inf},
      {"damping_ratio", "1", "modal damping ratio of every mode (and structural damping of the forced response)", 0.0,
       0, 10},
      {"element_length", "m", "target beam element length; every interval between items gets ceil(length / this)", 0.5,
       0, inf, true},
      {"added_mass_coefficient", "1", "Ca: annular added mass = Ca x displaced mud", 1.0, 0, 10},
      {"contact_stiffness", "N/m^e", "wall contact stiffness K of contact stabilizers", 1e8, 0, inf, true},
      {"contact_exponent", "1", "contact force exponent e (1 linear, 1.5 Hertz)", 1.0, 1, 3},
      {"bit_force", "N", "lateral bit force harmonic amplitude for the forced response (drillbond bha)", 0.0, 0, inf},
      {"bit_force_order", "1", "its frequency as a multiple of the rotary speed (3 for a tricone bit)", 1.0, 0, 100,
       true},
      {"torque", "N*m",
       "constant drive torque T coupling the planes (planes = 2): + T w_y''' in the x equation, - T w_x''' in y "
       "(Greenhill)",
       0.0},
      {"initial_amplitude", "m", "initial modal displacement of mode initial_mode in plane x", 0.0},
      {"initial_velocity_y", "m/s", "initial modal velocity of mode initial_mode in plane y (starts a whirl orbit)",
       0.0},
      {"initial_mode", "1", "the mode given initial_amplitude / initial_velocity_y", 1.0, 1, 200, false, true},
      {"rpm", "rev/min",
       "rotary speed of the string (counter-clockwise from +x to +y) for the blades' wall friction (not used with "
       "the spin port connected)",
       0.0},
      {"friction_velocity", "m/s", "blade friction regularisation: tanh(v_t / v_reg) replaces sign(v_t)", 1e-3, 0, inf,
       true},
  };
  for (auto& p : mud_drag_parameters()) info.parameters.push_back(std::move(p));
  for (auto& p : AxialLateralCoupling::parameters()) info.parameters.push_back(std::move(p));
  const double unset = std::numeric_limits<double>::quiet_NaN();
  const ParameterInfo position{"position", "m", "distance from the bit, checked against the lengths below it (1 mm)",
                               unset,      0,   inf};
  const ParameterInfo unbalance{"unbalance", "kg*m", "mass unbalance m e for the forced response", 0.0, 0, inf};
  info.children = {
      {"bit",
       "optional, first: the bit",
       {{"diameter", "m", "bit diameter (the hole diameter unless hole_diameter)", unset, 0, inf, true}},
       {{"condition", "lateral end condition at the bit: pinned (default, bit at hole centre), fixed or free"}}},
      {"section",
       "a tubular section from the current position up",
       {{"length", "m", "length", std::nullopt, 0, inf, true},
        {"outer_diameter", "m", "outer diameter", std::nullopt, 0, inf, true},
        {"inner_diameter", "m", "bore (0 = solid)", 0.0, 0, inf},
        {"youngs_modulus", "Pa", "Young's modulus E", 210e9, 0, inf, true},
        {"density", "kg/m^3", "material density", 7850.0, 0, inf, true},
        {"connection_mass", "kg", "extra mass of the connection (tool joint) at the section's top", 0.0, 0, inf},
        unbalance,
        position},
       {{"name", "item name (default section<k>)"}}},
      {"stabilizer",
       "a stabilizer at the current position (between sections)",
       {{"blade_diameter", "m", "blade diameter (default: the hole, full gauge)", unset, 0, inf, true},
        {"blade_length", "m",
         "blade length, centred on the position (0: a point support); pins or contacts at both ends", 0.0, 0, inf},
        {"friction", "1", "Coulomb friction of the blades on the wall (pinned=\"false\", planes = 2)", 0.0, 0, 2},
        position},
       {{"name", "item name (default stabilizer<k>)"},
        {"pinned", "true (default): ideal pin at the hole centre; false: wall contact with gauge clearance"}}},
      {"mass",
       "a lumped item at the current position (MWD pulser, motor power section, jar)",
       {{"mass", "kg", "lateral mass", std::nullopt, 0, inf},
        {"inertia", "kg*m^2", "transverse (diametral) mass moment of inertia, on the slope dof", 0.0, 0, inf},
        unbalance,
        position},
       {{"name", "item name (default mass<k>)"}}},
      {"top", "optional, last: the top of the BHA", {}, {{"condition", "pinned (default), fixed or free"}}},
  };
  info.ports = {{"<point>.x", PortDomain::Lateral, PortEnd::MassLike,
                 "one per <point name x>: a 1-junction whose flow is the lateral velocity in plane x there; its effort "
                 "a lateral force (force sources into it, contacts from it; several connections add their forces)",
                 0},
                {"<point>.y", PortDomain::Lateral, PortEnd::MassLike, "the same in plane y (planes = 2)", 0},
                {"<point>", PortDomain::Lateral, PortEnd::MassLike, "planes = 1 only: the same as <point>.x", 0}};
  info.ports.push_back({"spin", PortDomain::Rotational, PortEnd::SpringLike,
                        "optional: 1-junction at the string's angular velocity Omega (x -> y positive); effort = the "
                        "contact stabilizers' friction torque. Connected, their blades slide at r_b Omega + whirl "
                        "instead of the constant rpm and the torque loads that rotation: <connect from=\"pipe.bottom\" "
                        "to=\"bha.spin\"/>"});
  for (auto& p : AxialLateralCoupling::ports()) info.ports.push_back(std::move(p));
  info.outputs = {
      {"<point>.x.displacement", "m", "w_x(s) = sum phi_n(s) eta_xn (points and contact stabilizers)"},
      {"<point>.y.displacement", "m", "w_y(s)"},
      {"<point>.x.velocity", "m/s", "sum phi_n(s) p_xn / m_n"},
      {"<point>.y.velocity", "m/s", "likewise in y"},
      {"<point>.radial", "m", "sqrt(w_x^2 + w_y^2)"},
      {"<point>.side_force", "N", "contact stabilizers only: wall contact force K pos(r - c)^e"},
      {"<point>.friction_force", "N",
       "contact stabilizers with planes = 2 only: the wall's tangential force on the blades along (-y, x)/r (- mu N "
       "when the blades slide forward; 0 without friction)"},
      {"<point>.friction_torque", "N*m",
       "the torque of the wall's friction on the blades against the rotation, mu N r_b tanh(v_t / v_reg) summed over "
       "the blade's contacts, 0 without friction (contact stabilizers with planes = 2, spin connected)"},
      {"mode<n>.x.displacement", "m", "modal displacement eta_n in plane x (y likewise)"},
      {"frequency<n>", "Hz", "FE natural frequency of mode n under the axial force (negative: statically unstable)"},
      {"participation", "1", "sum of the retained modes' effective lateral mass fractions"},
  };
  for (auto& o : AxialLateralCoupling::outputs()) info.outputs.push_back(std::move(o));
  // A 10 m slick collar pinned at both ends (6-3/4 in x 2-13/16 in steel).
  ChildSpec collar;
  collar.tag = "section";
  collar.numbers = {{"length", 10.0}, {"outer_diameter", 0.1715}, {"inner_diameter", 0.0714}};
  info.example = {{{"planes", 2.0}, {"modes", 4.0}}, {{"mid", 5.0}}};
  info.example_children = {collar};
  return info;
}

}  // namespace drillbond::components
