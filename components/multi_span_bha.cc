#include "components/multi_span_bha.h"

#include "components/modal_torque.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace drillbond::components {

namespace {

// Largest dense FE problem built (2 DOF per node): 4000 DOF is 128 MB per matrix and seconds of dsygv.
constexpr double kMaxDenseBeamDof = 4000;

constexpr std::size_t kMaxSections = 4, kMaxStabilizers = 4;

// Lateral reaction of a stabilizer pin at a static state: in each plane R = sum_n c_n eta_n (the
// coefficients: MultiSpanBha::reactions), |R| over the planes.
class BhaPinReactionOutput final : public OutputFunction {
 public:
  using StateRef = std::pair<std::string, std::size_t>;
  BhaPinReactionOutput(std::vector<std::vector<StateRef>> states, std::vector<std::vector<double>> coefs)
      : states_(std::move(states)), coefs_(std::move(coefs)) {}
  void bind(const ModelLayout& layout) override {
    index_.assign(states_.size(), {});
    for (std::size_t pl = 0; pl < states_.size(); ++pl)
      for (const auto& [element, port] : states_[pl]) index_[pl].push_back(layout.state_index(element, port));
  }
  double value(const RunView& run) const override {
    double sum2 = 0;
    for (std::size_t pl = 0; pl < index_.size(); ++pl) {
      double r = 0;
      for (std::size_t n = 0; n < index_[pl].size(); ++n) r += coefs_[pl][n] * run.x[index_[pl][n]];
      sum2 += r * r;
    }
    return std::sqrt(sum2);
  }

 private:
  std::vector<std::vector<StateRef>> states_;
  std::vector<std::vector<double>> coefs_;
  std::vector<std::vector<std::size_t>> index_;
};

// value = fn(t, states), states given as (element, port): works for one-port C's and field ports.
class PortStateOutput final : public OutputFunction {
 public:
  PortStateOutput(std::vector<std::pair<std::string, std::size_t>> refs, StateFunctionOutput::Fn fn)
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

std::string who(const ComponentArgs& a) { return "component '" + a.id + "': "; }

std::vector<fe::BeamSection> read_sections(const ComponentArgs& a) {
  std::vector<fe::BeamSection> out;
  const double E = a.get("youngs_modulus"), rho = a.get("density");
  const double rho_m = a.get("mud_density"), Ca = a.get("added_mass_coefficient");
  bool ended = false;
  for (std::size_t k = 1; k <= kMaxSections; ++k) {
    const std::string p = "section" + std::to_string(k) + "_";
    const double L = a.get(p + "length"), Do = a.get(p + "outer_diameter"), Di = a.get(p + "inner_diameter");
    if (L == 0) {
      ended = true;
      continue;
    }
    if (ended)
      throw ModelError(a.where, who(a) + p + "length = " + format_number(L) +
                                    " m but an earlier section has length 0: sections are "
                                    "numbered from the bit upward without gaps");
    if (!(Do > 0))
      throw ModelError(a.where,
                       who(a) + p + "outer_diameter must be > 0 for a section of length " + format_number(L) + " m");
    if (Di >= Do)
      throw ModelError(a.where, who(a) + p + "inner_diameter = " + format_number(Di) + " m must be smaller than " + p +
                                    "outer_diameter = " + format_number(Do) + " m");
    out.push_back(fe::tube_section(L, E, rho, Do, Di, rho_m, Ca));
  }
  if (out.empty()) throw ModelError(a.where, who(a) + "section1_length must be > 0");
  return out;
}

fe::EndCondition end_condition(double v) { return static_cast<fe::EndCondition>(static_cast<int>(v)); }

}  // namespace

MultiSpanBha::MultiSpanBha(const ComponentArgs& a)
    : Component(a),
      sections_(read_sections(a)),
      profile_(a.get("wob"), a.get("density"), a.get("mud_density"), sections_) {
  double L = 0;
  for (const auto& s : sections_) L += s.length;
  for (std::size_t k = 1; k <= kMaxStabilizers; ++k) {
    const std::string name = "stabilizer" + std::to_string(k) + "_position";
    const double s = a.get(name);
    if (s == 0) continue;
    if (!(s > 0 && s < L))
      fail(name + " = " + format_number(s) + " m is not inside the BHA (0, " + format_number(L) + ") m (0 = unused)");
    for (double o : stabilizers_)
      if (std::fabs(o - s) < 1e-9 * L) fail(name + " = " + format_number(s) + " m duplicates another stabilizer");
    stabilizers_.push_back(s);
  }
  std::sort(stabilizers_.begin(), stabilizers_.end());
  torque_ = a.get("torque");
  if (torque_ != 0.0 && a.get("planes") != 2.0)
    fail("torque = " + format_number(torque_) + " N*m couples the two lateral planes: it needs planes = 2");
  n_modes_ = static_cast<std::size_t>(a.get("modes"));
  planes_ = static_cast<std::size_t>(a.get("planes"));
  initial_mode_ = static_cast<std::size_t>(a.get("initial_mode"));
  eta0_ = a.get("initial_amplitude");
  eta_dot0_y_ = a.get("initial_velocity_y");

  fe::BeamModel model;
  model.sections = sections_;
  model.pinned_at = stabilizers_;
  model.bit = end_condition(a.get("bit_condition"));
  model.top = end_condition(a.get("top_condition"));
  model.elements_per_span = static_cast<int>(a.get("elements_per_span"));
  const fe::AxialForceProfile profile = profile_;
  const double wob = a.get("wob");
  if (a.get("include_weight") != 0.0) model.axial_force = [profile](double s) { return profile.effective(s); };
  else if (wob != 0.0) model.axial_force = [wob](double) { return -wob; };
  include_weight_ = a.get("include_weight") != 0.0;
  {
    // The FE eigenproblem is dense: refuse before allocating what cannot be solved (a 2000-element
    // span on three spans is 12002 DOF, 1.2 GB per matrix and hours of dsygv; it ended in bad_alloc).
    const double elements = static_cast<double>(stabilizers_.size() + 1) * model.elements_per_span;
    const double dof = 2 * (elements + 1);
    if (dof > kMaxDenseBeamDof)
      fail("about " + format_number(elements) + " beam elements (" + format_number(dof) +
           " degrees of freedom) need dense " + format_number(dof) + " x " + format_number(dof) + " FE matrices of " +
           format_number(8 * dof * dof / 1e9) +
           " GB each (about six are held) and ~dof^3 = " + format_number(dof * dof * dof) + " operations; at most " +
           format_number(kMaxDenseBeamDof) + " degrees of freedom: lower elements_per_span");
  }
  try {
    beam_ = fe::solve_beam(model, n_modes_);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (beam_.size() < n_modes_)
    fail("modes = " + std::to_string(n_modes_) + " but the mesh has only " + std::to_string(beam_.size()) +
         " free degrees of freedom; raise elements_per_span");
  if (initial_mode_ > n_modes_ && (eta0_ != 0.0 || eta_dot0_y_ != 0.0))
    fail("initial_mode = " + std::to_string(initial_mode_) + " but only " + std::to_string(n_modes_) +
         " modes are kept");

  const double zeta = a.get("damping_ratio");
  for (std::size_t n = 1; n <= n_modes_; ++n) {
    const double m = beam_.modal_mass(n - 1), w2 = beam_.omega_squared(n - 1);
    m_.push_back(m);
    k_.push_back(m * w2);
    c_.push_back(2.0 * zeta * m * std::sqrt(std::fabs(w2)));
  }
  {
    std::vector<std::pair<double, double>> top_and_diameter;  // section tops from the bit, and their OD
    double top = 0;
    for (std::size_t k = 1; k <= sections_.size(); ++k)
      top_and_diameter.emplace_back(top += sections_[k - 1].length,
                                    a.get("section" + std::to_string(k) + "_outer_diameter"));
    mud_drag_ = make_mud_drag_law(a, beam_, n_modes_, planes_, [&top_and_diameter](double x) {
      for (const auto& [t, d] : top_and_diameter)
        if (x <= t) return d;
      return top_and_diameter.back().second;
    });
  }
  if (torque_ != 0.0 && planes_ == 2) {
    // Modal torque coupling (components/modal_torque.h): conservative W and end-slope S, x-y block.
    double scale = 0;
    for (double k : k_) scale = std::max(scale, std::fabs(k));
    ModalTorque t = modal_torque(beam_, n_modes_, torque_, scale);
    torque_w_ = std::move(t.conservative);
    torque_s_ = std::move(t.end);
    coupled_ = true;
  }
  for (const auto& p : a.points) {
    const SourceLocation& loc = p.where.known() ? p.where : where();
    const std::string w = "component '" + id() + "': point '" + p.name + "'";
    if (!(p.x >= 0.0 && p.x <= L))
      throw ModelError(loc, w + " at x = " + format_number(p.x) + " m is outside the BHA [0, " + format_number(L) +
                                "] m (x from the bit)");
    if (p.name.empty() || p.name.find('.') != std::string::npos || numbered_name(p.name, "mode") ||
        numbered_name(p.name, "frequency"))
      throw ModelError(loc, w + ": a point name must be non-empty, contain no '.', and not be 'mode<n>'");
    if (a.get("axial_segments") > 0 && AxialLateralCoupling::is_port(p.name))
      throw ModelError(loc, w + ": 'top' and 'bottom' are the axial ports of a BHA with axial_segments > 0");
    points_.push_back({p.name, p.x});
  }
  if (a.get("axial_segments") > 0) {
    const double E = a.get("youngs_modulus"), rho = a.get("density");
    const auto area = [sections = sections_](double s) {
      double top = 0;
      for (const auto& sec : sections) {
        top += sec.length;
        if (s < top) return sec.area;
      }
      return sections.back().area;
    };
    FeAxialInput in = read_axial_options(
        a, [this](std::size_t pl, std::size_t n) { return mode_junction(pl, n); }, field_element());
    in.beam = &beam_;
    in.axial_stiffness = [E, area](double s) { return E * area(s); };
    in.mass_per_length = [rho, area](double s) { return rho * area(s); };
    in.area = area;
    in.compression = [this](double s) { return -axial_force(s); };
    double top = 0;
    for (const auto& sec : sections_) in.breakpoints.push_back(top += sec.length);
    auto made = make_fe_axial_coupling(id(), where(), in);
    axial_.emplace(std::move(made.coupling));
    axial_geometric_ = std::move(made.geometric);
  }
}

double MultiSpanBha::axial_force(double s) const {
  return include_weight_ ? profile_.effective(s) : profile_.effective(0.0);
}

double MultiSpanBha::shape(std::size_t n, double s) const {
  for (double st : stabilizers_)
    if (std::fabs(s - st) < 1e-12 * length()) return 0.0;
  const double v = beam_.shape(n - 1, s);
  return std::fabs(v) < 1e-12 ? 0.0 : v;
}

const MultiSpanBha::Point* MultiSpanBha::find_point(const std::string& name) const {
  for (const auto& p : points_)
    if (p.name == name) return &p;
  return nullptr;
}

PortRef MultiSpanBha::port(const std::string& port) const {
  if (axial_ && AxialLateralCoupling::is_port(port)) return axial_->port(port);
  std::vector<std::string> names;
  for (const auto& p : points_) {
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

void MultiSpanBha::build(const BuildContext& ctx) {
  BondGraph& g = ctx.graph();
  const auto element = [&](const std::string& eid, ElementKind kind, LawPtr law = nullptr,
                           std::vector<double> x0 = {}) {
    Element e = make_element(eid, kind, id(), where(), std::move(law));
    e.initial_state = std::move(x0);
    g.add_element(std::move(e));
  };
  for (std::size_t pl = 0; pl < planes_; ++pl)
    for (std::size_t n = 1; n <= n_modes_; ++n) {
      const double m = m_[n - 1], k = k_[n - 1], c = c_[n - 1];
      const double q0 = (pl == 0 && n == initial_mode_) ? eta0_ : 0.0;
      element(mode_junction(pl, n), ElementKind::One);
      const double p0 = (pl == 1 && n == initial_mode_) ? m * eta_dot0_y_ : 0.0;
      element(mass_element(pl, n), ElementKind::I, std::make_shared<LinearLaw>(1.0 / m, true), {p0});
      g.add_bond(mode_junction(pl, n), mass_element(pl, n), where());
      if (!field_stiffness()) {
        element(stiffness_element(pl, n), ElementKind::C, std::make_shared<LinearLaw>(k), std::vector<double>{q0});
        g.add_bond(mode_junction(pl, n), stiffness_element(pl, n), where());
      }
      if (c > 0) {
        element(damping_element(pl, n), ElementKind::R, std::make_shared<LinearLaw>(c));
        g.add_bond(mode_junction(pl, n), damping_element(pl, n), where());
      }
    }
  const ModalJunctions fields{id(), where(), planes_, n_modes_};
  if (field_stiffness()) {
    // With axial DOFs the prestress's geometric share is in K: the coupling field takes it away at t = 0.
    std::vector<double> q0(planes_ * n_modes_, 0.0);
    if (initial_mode_ <= n_modes_) q0[initial_mode_ - 1] = eta0_;
    bind_modal_stiffness_field(g, fields, {k_, axial_geometric_, torque_w_, torque_s_, std::move(q0)});
  }
  bind_mud_drag_field(g, fields, mud_drag_);
  for (const auto& p : points_)
    for (std::size_t pl = 0; pl < planes_; ++pl) {
      if (!ctx.connected(p.name + (pl ? ".y" : ".x")) && !(planes_ == 1 && ctx.connected(p.name))) continue;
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
  if (axial_) axial_->build(ctx);
}

std::optional<double> MultiSpanBha::port_position(const std::string& port) const {
  for (const auto& p : points_)
    if (port == p.name + ".x" || port == p.name + ".y" || (planes_ == 1 && port == p.name)) return p.x;
  return std::nullopt;
}

std::vector<ReactionReport> MultiSpanBha::reactions() const {
  // Loads reach the BHA through its points, so at a static state the point forces F follow from the modal
  // forces k_n eta_n = sum_p phi_n(x_p) F_p (least squares, exact while points <= modes), and each pin's
  // reaction is G^T F with G_p the pin's reaction to a unit load at point p from a full (untruncated) FE
  // static solve. Both steps are linear, so R = sum_n c_n eta_n. With more points than modes the
  // truncated modal form (K phi_n) at the pin is used instead (it converges slowly with the modes).
  std::vector<ReactionReport> out;
  const auto& nodes = beam_.nodes();
  const auto& K = beam_.stiffness_matrix();
  const auto& free = beam_.free_dofs();
  const auto nf = static_cast<Eigen::Index>(free.size());
  const auto np = static_cast<Eigen::Index>(points_.size());
  const auto nm = static_cast<Eigen::Index>(n_modes_);
  const bool from_points = np > 0 && np <= nm;
  Eigen::MatrixXd Kff(nf, nf);
  for (Eigen::Index a = 0; a < nf; ++a)
    for (Eigen::Index b = 0; b < nf; ++b)
      Kff(a, b) = K(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
  const Eigen::LDLT<Eigen::MatrixXd> solver(Kff);
  // Nodal load vectors of unit point loads (split linearly between the two nodes around the point).
  std::vector<Eigen::VectorXd> loads;
  for (const auto& p : points_) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(K.rows());
    const auto hi = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), p.x) - nodes.begin()), nodes.size() - 1);
    const std::size_t lo = hi == 0 ? 0 : hi - 1;
    const double t = hi == lo ? 0.0 : std::clamp((p.x - nodes[lo]) / (nodes[hi] - nodes[lo]), 0.0, 1.0);
    b[static_cast<Eigen::Index>(2 * lo)] += 1 - t;
    b[static_cast<Eigen::Index>(2 * hi)] += t;
    loads.push_back(std::move(b));
  }
  Eigen::MatrixXd phi(np, nm);
  for (Eigen::Index p = 0; p < np; ++p)
    for (Eigen::Index n = 0; n < nm; ++n)
      phi(p, n) = shape(static_cast<std::size_t>(n + 1), points_[static_cast<std::size_t>(p)].x);
  for (std::size_t k = 0; k < stabilizers_.size(); ++k) {
    const double s = stabilizers_[k];
    const auto it = std::min_element(nodes.begin(), nodes.end(),
                                     [s](double a, double b) { return std::fabs(a - s) < std::fabs(b - s); });
    const auto dof = static_cast<Eigen::Index>(2 * static_cast<std::size_t>(it - nodes.begin()));
    Eigen::VectorXd c(nm);
    if (from_points) {
      Eigen::VectorXd G(np);
      for (Eigen::Index p = 0; p < np; ++p) {
        const auto& b = loads[static_cast<std::size_t>(p)];
        Eigen::VectorXd bf(nf);
        for (Eigen::Index a = 0; a < nf; ++a) bf[a] = b[free[static_cast<std::size_t>(a)]];
        const Eigen::VectorXd uf = solver.solve(bf);
        Eigen::VectorXd u = Eigen::VectorXd::Zero(K.rows());
        for (Eigen::Index a = 0; a < nf; ++a) u[free[static_cast<std::size_t>(a)]] = uf[a];
        G[p] = K.row(dof).dot(u) - b[dof];
      }
      const Eigen::VectorXd y = (phi * phi.transpose()).ldlt().solve(G);
      for (Eigen::Index n = 0; n < nm; ++n) c[n] = k_[static_cast<std::size_t>(n)] * phi.col(n).dot(y);
    } else {
      for (Eigen::Index n = 0; n < nm; ++n) c[n] = K.row(dof).dot(beam_.vector(static_cast<std::size_t>(n)));
    }
    std::vector<std::vector<BhaPinReactionOutput::StateRef>> states(planes_);
    std::vector<std::vector<double>> coefs(planes_);
    for (std::size_t pl = 0; pl < planes_; ++pl)
      for (std::size_t n = 1; n <= n_modes_; ++n) {
        states[pl].push_back(displacement_state(pl, n));
        coefs[pl].push_back(c[static_cast<Eigen::Index>(n - 1)]);
      }
    ReactionReport r;
    r.name = id() + ".stabilizer" + std::to_string(k + 1);
    r.position_m = s;
    r.side_force = std::make_shared<BhaPinReactionOutput>(std::move(states), std::move(coefs));
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<double> MultiSpanBha::initial_displacement(const std::string& port, const BuildContext& ctx) const {
  if (axial_ && AxialLateralCoupling::is_port(port)) return axial_->initial_displacement(port, ctx);
  for (const auto& p : points_) {
    if (port == p.name + ".x" || (planes_ == 1 && port == p.name))
      return initial_mode_ <= n_modes_ ? shape(initial_mode_, p.x) * eta0_ : 0.0;
    if (port == p.name + ".y") return 0.0;
  }
  return std::nullopt;
}

std::shared_ptr<OutputFunction> MultiSpanBha::output(const std::string& name) const {
  if (axial_)
    if (auto out = axial_->output(name)) return out;
  // "<point>.<plane>.<what>" or "<point>.radial"
  const auto first = name.find('.');
  if (first != std::string::npos) {
    const std::string head = name.substr(0, first), rest = name.substr(first + 1);
    if (const Point* p = find_point(head)) {
      const auto lin = [&](std::size_t pl, bool velocity) -> std::shared_ptr<OutputFunction> {
        std::vector<std::pair<std::string, std::size_t>> refs;
        std::vector<double> coefs;
        for (std::size_t n = 1; n <= n_modes_; ++n) {
          const double phi = shape(n, p->x);
          refs.push_back(velocity ? std::pair<std::string, std::size_t>{mass_element(pl, n), 0}
                                  : displacement_state(pl, n));
          coefs.push_back(velocity ? phi / m_[n - 1] : phi);
        }
        return std::make_shared<PortStateOutput>(refs, [coefs](double, const std::vector<double>& x) {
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
      if (planes_ == 1 && rest == "displacement") return lin(0, false);
      if (planes_ == 1 && rest == "velocity") return lin(0, true);
      if (rest == "radial") {
        std::vector<std::pair<std::string, std::size_t>> elems;
        std::vector<double> phi;
        for (std::size_t pl = 0; pl < planes_; ++pl)
          for (std::size_t n = 1; n <= n_modes_; ++n) {
            elems.push_back(displacement_state(pl, n));
            phi.push_back(shape(n, p->x));
          }
        const std::size_t N = n_modes_, P = planes_;
        return std::make_shared<PortStateOutput>(elems, [N, P, phi](double, const std::vector<double>& s) {
          double x = 0, y = 0;
          for (std::size_t n = 0; n < N; ++n) x += phi[n] * s[n];
          if (P == 2)
            for (std::size_t n = 0; n < N; ++n) y += phi[N + n] * s[N + n];
          return std::sqrt(x * x + y * y);
        });
      }
    }
    if (const auto n = numbered_name(head, "mode"); n && *n <= n_modes_)
      for (std::size_t pl = 0; pl < planes_; ++pl)
        if (rest == std::string(pl ? "y" : "x") + ".displacement")
          return std::make_shared<PortStateOutput>(std::vector{displacement_state(pl, *n)},
                                                   [](double, const std::vector<double>& x) { return x[0]; });
  }
  if (const auto n = numbered_name(name, "frequency"); n && *n <= n_modes_)
    return std::make_shared<ConstantOutput>(frequency(*n));
  if (name == "participation") return std::make_shared<ConstantOutput>(participation());
  std::vector<std::string> known;
  for (const auto& p : points_) {
    for (std::size_t pl = 0; pl < planes_; ++pl) {
      known.push_back(p.name + (pl ? ".y" : ".x") + ".displacement");
      known.push_back(p.name + (pl ? ".y" : ".x") + ".velocity");
    }
    known.push_back(p.name + ".radial");
  }
  const std::string range = " (n = 1.." + std::to_string(n_modes_) + ")";
  known.push_back("mode<n>.x.displacement" + range);
  known.push_back("frequency<n>" + range);
  known.push_back("participation");
  if (axial_)
    for (const auto& o : AxialLateralCoupling::output_names(axial_->segments())) known.push_back(o);
  unknown_output(name, known);
}

std::vector<std::string> MultiSpanBha::notes() const {
  std::vector<std::string> out;
  if (axial_) out = axial_->notes();
  std::string f = "lateral modes (FE, " + std::to_string(beam_.element_count()) + " elements):";
  for (std::size_t n = 1; n <= n_modes_; ++n)
    f += (n > 1 ? "," : "") + std::string(" f") + std::to_string(n) + " = " + format_number(frequency(n), 4) + " Hz";
  f += "; effective-mass participation of the retained modes " + format_number(100 * participation(), 4) + " %";
  out.push_back(f);
  if (participation() < 0.9)
    out.push_back("the " + std::to_string(n_modes_) + " retained modes carry only " +
                  format_number(100 * participation(), 3) +
                  " % of the lateral mass (< 90 %): raise 'modes' for forced response at the points");
  std::vector<std::size_t> unstable;
  for (std::size_t n = 1; n <= n_modes_; ++n)
    if (k_[n - 1] < 0 && std::fabs(beam_.omega_squared(n - 1)) > 1e-9 * std::fabs(beam_.omega_squared(n_modes_ - 1)))
      unstable.push_back(n);
  if (!unstable.empty()) {
    std::string s = "mode";
    for (std::size_t n : unstable) s += " " + std::to_string(n);
    out.push_back(s +
                  " has negative modal stiffness: the effective axial compression buckles the BHA (contacts bound it)");
  }
  if (const double np = profile_.neutral_point(); include_weight_ && np > 0 && np < length())
    out.push_back("neutral point of the effective axial force at " + format_number(np, 4) +
                  " m from the bit, inside the BHA");
  for (const auto& p : points_)
    for (std::size_t n = 1; n <= n_modes_; ++n)
      if (shape(n, p.x) == 0.0) {
        out.push_back("point '" + p.name + "' at x = " + format_number(p.x) + " m is a node of mode " +
                      std::to_string(n));
        break;
      }
  return out;
}

ComponentInfo MultiSpanBha::info() {
  ComponentInfo info;
  info.type = "MultiSpanBha";
  info.summary =
      "Legacy numbered form of Bha ('drillbond upgrade' rewrites it as a Bha list): BHA of up to 4 tubular sections "
      "over up to 4 stabilizers (pinned), lateral motion in 1 or 2 planes, under the "
      "effective axial force -WOB + buoyed weight; N modes from a Hermite beam FE eigen-analysis. Points add ports "
      "'<point>.x', '<point>.y' (x = distance from the bit).";
  info.accepts_points = true;
  const double inf = 1e300;
  std::vector<ParameterInfo> ps;
  for (std::size_t k = 1; k <= kMaxSections; ++k) {
    const std::string p = "section" + std::to_string(k) + "_";
    const std::string which = k == 1 ? " (the lowest, at the bit)" : " (0 = unused)";
    ps.push_back({p + "length", "m", "length of section " + std::to_string(k) + which,
                  k == 1 ? std::optional<double>() : std::optional<double>(0.0), 0, inf, k == 1});
    ps.push_back({p + "outer_diameter", "m", "outer diameter of section " + std::to_string(k),
                  k == 1 ? std::optional<double>() : std::optional<double>(0.0), 0, inf});
    ps.push_back({p + "inner_diameter", "m", "bore of section " + std::to_string(k) + " (0 = solid)", 0.0, 0, inf});
  }
  for (std::size_t k = 1; k <= kMaxStabilizers; ++k)
    ps.push_back({"stabilizer" + std::to_string(k) + "_position", "m",
                  "distance of stabilizer " + std::to_string(k) + " from the bit (a pinned support, w = 0); 0 = unused",
                  0.0, 0, inf});
  const std::vector<ParameterInfo> rest = {
      {"youngs_modulus", "Pa", "Young's modulus E (all sections)", 210e9, 0, inf, true},
      {"density", "kg/m^3", "steel density (all sections)", 7850.0, 0, inf, true},
      {"mud_density", "kg/m^3", "mud density: buoyancy in w_b and added + internal mud mass", 0.0, 0, inf},
      {"added_mass_coefficient", "1", "Ca: annular added mass = Ca x displaced mud", 1.0, 0, 10},
      {"bit_condition", "1", "lateral end condition at the bit: 0 pinned, 1 fixed, 2 free", 0.0, 0, 2, false, true},
      {"top_condition", "1", "lateral end condition at the top of the last section: 0 pinned, 1 fixed, 2 free", 0.0, 0,
       2, false, true},
      {"wob", "N", "weight on bit; N_eff(s) = -wob + int (rho - rho_m) g A ds (tension positive)", 0.0},
      {"include_weight", "1", "1: N_eff includes the buoyed weight; 0: constant N = -wob (for checks)", 1.0, 0, 1,
       false, true},
      {"elements_per_span", "1", "beam elements between consecutive supports", 20.0, 1, 2000, false, true},
      {"modes", "1", "lateral modes kept per plane", 6.0, 1, 200, false, true},
      {"damping_ratio", "1", "modal damping ratio: c_n = 2 zeta m_n |w_n|", 0.0, 0, 10},
      {"torque", "N*m",
       "constant drive torque T coupling the planes (planes = 2): + T w_y''' in the x equation, - T w_x''' in y; see "
       "docs, 'Torque'",
       0.0},
      {"planes", "1", "1 (x only) or 2 (x and y, identical stiffness)", 2.0, 1, 2, false, true},
      {"initial_amplitude", "m", "initial modal displacement of mode initial_mode in plane x", 0.0},
      {"initial_velocity_y", "m/s", "initial modal velocity of mode initial_mode in plane y (starts a whirl orbit)",
       0.0},
      {"initial_mode", "1", "the mode given initial_amplitude / initial_velocity_y", 1.0, 1, 200, false, true},
  };
  ps.insert(ps.end(), rest.begin(), rest.end());
  // After damping_ratio, where they were listed before they were shared with Bha.
  const auto damping =
      std::find_if(ps.begin(), ps.end(), [](const ParameterInfo& p) { return p.name == "damping_ratio"; });
  const auto drag = mud_drag_parameters();
  ps.insert(damping + 1, drag.begin(), drag.end());
  for (auto& p : AxialLateralCoupling::parameters()) ps.push_back(std::move(p));
  info.parameters = std::move(ps);
  info.ports = {{"<point>.x", PortDomain::Lateral, PortEnd::MassLike,
                 "one per <point name x>: a 1-junction whose flow is the lateral velocity in plane x there (sum "
                 "phi_n eta_n'); its effort a lateral force. Force sources connect into it, contacts from it; "
                 "several connections add their forces.",
                 0},
                {"<point>.y", PortDomain::Lateral, PortEnd::MassLike, "the same in plane y (planes = 2)", 0},
                {"<point>", PortDomain::Lateral, PortEnd::MassLike, "planes = 1 only: the same as <point>.x", 0}};
  info.outputs = {
      {"<point>.x.displacement", "m", "w_x(s) = sum phi_n(s) eta_xn"},
      {"<point>.y.displacement", "m", "w_y(s)"},
      {"<point>.x.velocity", "m/s", "sum phi_n(s) p_xn / m_n"},
      {"<point>.y.velocity", "m/s", "sum phi_n(s) p_yn / m_n"},
      {"<point>.radial", "m", "sqrt(w_x^2 + w_y^2)"},
      {"<point>.displacement", "m", "planes = 1 only: <point>.x.displacement"},
      {"<point>.velocity", "m/s", "planes = 1 only: <point>.x.velocity"},
      {"mode<n>.x.displacement", "m", "modal displacement eta_n in plane x"},
      {"mode<n>.y.displacement", "m", "modal displacement eta_n in plane y"},
      {"frequency<n>", "Hz", "FE natural frequency of mode n under the axial force (negative: statically unstable)"},
      {"participation", "1", "sum of the retained modes' effective lateral mass fractions"},
  };
  for (auto& p : AxialLateralCoupling::ports()) info.ports.push_back(std::move(p));
  for (auto& o : AxialLateralCoupling::outputs()) info.outputs.push_back(std::move(o));
  info.example = {{{"section1_length", 30.0},
                   {"section1_outer_diameter", 0.2032},
                   {"section1_inner_diameter", 0.0714},
                   {"stabilizer1_position", 12.0},
                   {"wob", 5e4},
                   {"mud_density", 1200.0},
                   {"elements_per_span", 8.0},
                   {"modes", 3.0},
                   {"damping_ratio", 0.02}},
                  {{"contact", 6.0}}};
  return info;
}

}  // namespace drillbond::components
