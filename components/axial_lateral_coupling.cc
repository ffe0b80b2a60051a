#include "components/axial_lateral_coupling.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace drillbond::components {

namespace {

std::string coordinate_state_name(const LateralCoordinate& c) {
  return c.field ? c.state_element + ".state" + std::to_string(c.state_port + 1) : c.state_element + ".state";
}

// Ratio of the MTF between lateral coordinate c and segment k: r = -(G_k eta)_c = -ds_k/deta_c, the
// dot product of row c of G_k with the coordinates. The compiled program evaluates it twice per RHS (the
// MTF's flow and effort ops) for every coordinate of every segment: 2 x segments x planes x modes^2
// terms per RHS, the coupling's whole cost. The row is bound as a dense run of coefficients from the
// lowest to the highest state index it reads (zeros where G_k has none) and evaluated as one contiguous
// dot product, without an index load per term: a plane's modes are adjacent states of the FE beams'
// C-field, every other state (q between the p's) for ModalBeamSpan's one-port C's. G_k is kept whole:
// a factor over the segment's Gauss points or its numerical rank would not be cheaper at 16-32 modes
// (docs/components/Bha.md, "Cost of the axial-lateral coupling").
class ShorteningRateLaw final : public Law {
 public:
  ShorteningRateLaw(std::vector<std::string> states, std::vector<double> coefs)
      : Law(0, 1), names_(std::move(states)), coefs_(std::move(coefs)) {}
  LawPtr bind(const StateResolver& r) const override {
    std::vector<std::size_t> index;
    for (const auto& n : names_) {
      const auto i = r.find_state(n);
      if (!i) throw std::invalid_argument("axial-lateral coupling cannot find state '" + n + "'");
      index.push_back(*i);
    }
    auto bound = std::make_shared<ShorteningRateLaw>(*this);
    bound->first_ = *std::min_element(index.begin(), index.end());
    bound->row_.assign(*std::max_element(index.begin(), index.end()) - bound->first_ + 1, 0.0);
    for (std::size_t k = 0; k < index.size(); ++k) bound->row_[index[k] - bound->first_] += coefs_[k];
    return bound;
  }
  bool depends_on_state() const override { return true; }
  void evaluate(const double*, double* out, const LawContext& ctx) const override {
    const auto n = static_cast<Eigen::Index>(row_.size());
    out[0] =
        -Eigen::Map<const Eigen::VectorXd>(row_.data(), n).dot(Eigen::Map<const Eigen::VectorXd>(ctx.x + first_, n));
  }
  std::string describe(const std::vector<std::string>&) const override {
    std::string d;
    for (std::size_t k = 0; k < names_.size(); ++k) d += (k ? " + " : "") + format_number(coefs_[k]) + "*" + names_[k];
    return "-(" + d + ")";
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> coefs_;
  std::size_t first_ = 0;    // bound: the row's lowest state index ...
  std::vector<double> row_;  // ... and its coefficients from there on
};

// value = fn(states) for states given by (element, port), one-port C's and field ports alike.
class CoupledStateOutput final : public OutputFunction {
 public:
  using Fn = std::function<double(const std::vector<double>&)>;
  CoupledStateOutput(std::vector<std::pair<std::string, std::size_t>> refs, Fn fn)
      : refs_(std::move(refs)), fn_(std::move(fn)) {}
  void bind(const ModelLayout& l) override {
    index_.clear();
    for (const auto& [e, p] : refs_) index_.push_back(l.state_index(e, p));
    buf_.assign(index_.size(), 0.0);
  }
  double value(const RunView& r) const override {
    for (std::size_t k = 0; k < index_.size(); ++k) buf_[k] = r.x[index_[k]];
    return fn_(buf_);
  }

 private:
  std::vector<std::pair<std::string, std::size_t>> refs_;
  Fn fn_;
  std::vector<std::size_t> index_;
  mutable std::vector<double> buf_;
};

std::optional<std::size_t> parse_segment(const std::string& s) {
  if (s.rfind("segment", 0) != 0) return std::nullopt;
  const std::string rest = s.substr(7);
  const auto dot = rest.find('.');
  if (dot == std::string::npos || rest.substr(dot) != ".force") return std::nullopt;
  return numbered_name("n" + rest.substr(0, dot), "n");
}

}  // namespace

AxialLateralCoupling::AxialLateralCoupling(std::string owner, SourceLocation where, AxialChainSpec spec,
                                           std::vector<LateralCoordinate> coordinates,
                                           std::vector<Eigen::MatrixXd> shortening)
    : owner_(std::move(owner)),
      where_(std::move(where)),
      spec_(std::move(spec)),
      coordinates_(std::move(coordinates)),
      G_(std::move(shortening)) {
  const std::size_t n = spec_.segment_length.size();
  if (n == 0 || spec_.segment_stiffness.size() != n || spec_.segment_mass.size() != n || spec_.prestress.size() != n ||
      G_.size() != n)
    throw std::invalid_argument("AxialLateralCoupling: inconsistent segment data");
  for (const auto& g : G_)
    if (g.rows() != static_cast<Eigen::Index>(coordinates_.size()) || g.cols() != g.rows())
      throw std::invalid_argument("AxialLateralCoupling: shortening matrix does not match the coordinates");
}

PortRef AxialLateralCoupling::port(const std::string& port) const {
  const bool top = port == "top";
  PortRef ref{top ? node_junction(0) : node_junction(segments()), port};
  if (const auto& spring = top ? spec_.top_spring : spec_.bottom_spring)
    ref.end = *spring ? PortEnd::SpringLike : PortEnd::MassLike;
  return ref;
}

std::optional<double> AxialLateralCoupling::initial_displacement(const std::string& port,
                                                                 const BuildContext& ctx) const {
  if (!is_port(port)) return std::nullopt;
  // The chain starts unstrained about its prestress, so both ends start where the top's peer does.
  if (const auto u = ctx.peer_initial_displacement("top")) return u;
  return ctx.peer_initial_displacement("bottom").value_or(0.0);
}

void AxialLateralCoupling::build(const BuildContext& ctx) {
  top_used_ = ctx.connected("top");
  bottom_used_ = ctx.connected("bottom");
  top_spring_ = ctx.end("top") == PortEnd::SpringLike;
  bottom_spring_ = ctx.end("bottom") == PortEnd::SpringLike;
  u_top0_ = ctx.peer_initial_displacement("top");
  u_bottom0_ = ctx.peer_initial_displacement("bottom");
  build(ctx.graph());
}

// Fraction of the masses of the segments next to node j that the node carries: half of each, a
// spring-type end's half moved to its neighbour (AxialRod's lumping).
double AxialLateralCoupling::tributary_share(std::size_t j, const std::vector<double>& per_segment) const {
  const std::size_t n = segments();
  const bool top = top_is_spring(), bottom = bottom_is_spring();
  const auto seg = [&](std::size_t k) { return per_segment[k - 1]; };  // k = 1..n
  double m = 0;
  if (j >= 1) m += 0.5 * seg(j);
  if (j < n) m += 0.5 * seg(j + 1);
  if (top) {
    if (j == 0) m = 0;
    else if (j == 1) m += 0.5 * seg(1);
  }
  if (bottom) {
    if (j == n) m = 0;
    else if (j + 1 == n) m += 0.5 * seg(n);
  }
  return m;
}

double AxialLateralCoupling::node_mass(std::size_t j) const { return tributary_share(j, spec_.segment_mass); }

double AxialLateralCoupling::node_load(std::size_t j) const {
  double f = j < spec_.node_load.size() ? spec_.node_load[j] : 0.0;
  if (spec_.end_prestress && j == 0) f += spec_.prestress.front();
  if (spec_.end_prestress && j == segments()) f -= spec_.prestress.back();
  return f;
}

double AxialLateralCoupling::shortening(const std::vector<double>& eta) const {
  const Eigen::Map<const Eigen::VectorXd> e(eta.data(), static_cast<Eigen::Index>(eta.size()));
  double s = 0;
  for (const auto& g : G_) s += 0.5 * e.dot(g * e);
  return s;
}

// Segment compressions q_k at t = 0: the prestress, less the deflection's shortening, with the ends
// at the undeflected chord length and the interior in axial equilibrium (one force change dN in all
// segments): q_k = (P_k + dN) / k_k with dN = -s_total / sum(1 / k_k).
std::vector<double> AxialLateralCoupling::initial_compression() const {
  std::vector<double> eta0;
  for (const auto& c : coordinates_) eta0.push_back(c.initial);
  double compliance = 0;
  for (double k : spec_.segment_stiffness) compliance += 1.0 / k;
  const double dN = -shortening(eta0) / compliance;
  std::vector<double> q;
  for (std::size_t k = 0; k < segments(); ++k) q.push_back((spec_.prestress[k] + dN) / spec_.segment_stiffness[k]);
  return q;
}

void AxialLateralCoupling::build(BondGraph& g) const {
  const std::size_t n = segments();
  if (top_is_spring() && bottom_is_spring() && n < 2)
    throw ModelError(where_,
                     "component '" + owner_ +
                         "': both axial ends are of type spring (set by top_end = bottom_end = 1, or because both ends "
                         "connect to something that sets the velocity) with 1 axial segment: no node would "
                         "carry mass; use axial_segments >= 2");
  const auto add = [&](const std::string& id, ElementKind kind, LawPtr law = nullptr, std::vector<double> x0 = {}) {
    Element e = make_element(id, kind, owner_, where_, std::move(law));
    if (!x0.empty()) e.initial_state = std::move(x0);
    g.add_element(std::move(e));
  };
  for (std::size_t j = 0; j <= n; ++j) {
    add(node_junction(j), ElementKind::One);
    const double m = node_mass(j);
    if (m > 0.0) {
      add(owner_ + ".axial.m" + std::to_string(j), ElementKind::I, std::make_shared<LinearLaw>(1.0 / m, true));
      g.add_bond(node_junction(j), owner_ + ".axial.m" + std::to_string(j), where_);
    }
    const double load_j = node_load(j);
    if (load_j != 0.0) {
      const std::string load = owner_ + ".axial.w" + std::to_string(j);
      add(load, ElementKind::Se, std::make_shared<ConstantLaw>(load_j));
      g.add_bond(load, node_junction(j), where_);
    }
    if (spec_.damping_per_length > 0.0 && m > 0.0) {
      const double c = spec_.damping_per_length * tributary_share(j, spec_.segment_length);
      add(owner_ + ".axial.c" + std::to_string(j), ElementKind::R, std::make_shared<LinearLaw>(c));
      g.add_bond(node_junction(j), owner_ + ".axial.c" + std::to_string(j), where_);
    }
  }
  const std::vector<double> q0 = initial_compression();
  for (std::size_t k = 1; k <= n; ++k) {
    add(force_junction(k), ElementKind::Zero);
    add(spring_element(k), ElementKind::C, std::make_shared<LinearLaw>(spec_.segment_stiffness[k - 1]), {q0[k - 1]});
    g.add_bond(node_junction(k - 1), force_junction(k), where_);
    g.add_bond(force_junction(k), node_junction(k), where_);
    g.add_bond(force_junction(k), spring_element(k), where_);
    const Eigen::MatrixXd& G = G_[k - 1];
    double scale = G.cwiseAbs().maxCoeff();
    for (std::size_t c = 0; c < coordinates_.size(); ++c) {
      std::vector<std::string> states;
      std::vector<double> coefs;
      for (std::size_t m = 0; m < coordinates_.size(); ++m) {
        const double v = G(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(m));
        if (std::fabs(v) <= 1e-13 * scale) continue;
        states.push_back(coordinate_state_name(coordinates_[m]));
        coefs.push_back(v);
      }
      if (states.empty()) continue;
      add(coupling_element(k, c), ElementKind::MTF, std::make_shared<ShorteningRateLaw>(states, coefs));
      g.add_bond(coordinates_[c].junction, coupling_element(k, c), where_);
      g.add_bond(coupling_element(k, c), force_junction(k), where_);
    }
  }
  // Displacement sensor: a C with a zero law on the top node integrates its velocity, exerts no force.
  add(top_sensor(), ElementKind::C, std::make_shared<LinearLaw>(0.0), {u_top0_ ? *u_top0_ : u_bottom0_.value_or(0.0)});
  g.add_bond(node_junction(0), top_sensor(), where_);
}

std::shared_ptr<OutputFunction> AxialLateralCoupling::output(const std::string& name) const {
  const std::size_t n = segments();
  if (name == "top.velocity" || name == "bottom.velocity")
    return std::make_shared<BondVariableOutput>(node_junction(name[0] == 't' ? 0 : n), BondVariableOutput::Which::Flow);
  const std::vector<double> q0 = initial_compression();
  std::vector<double> eta0;
  for (const auto& c : coordinates_) eta0.push_back(c.initial);
  // refs: coordinates, then springs 1..n, then the top sensor.
  std::vector<std::pair<std::string, std::size_t>> refs;
  for (const auto& c : coordinates_) refs.emplace_back(c.state_element, c.state_port);
  for (std::size_t k = 1; k <= n; ++k) refs.emplace_back(spring_element(k), 0);
  refs.emplace_back(top_sensor(), 0);
  const std::size_t nc = coordinates_.size();
  const auto G = G_;
  const auto s_k = [G, nc](const std::vector<double>& x, std::size_t k) {
    const Eigen::Map<const Eigen::VectorXd> e(x.data(), static_cast<Eigen::Index>(nc));
    return 0.5 * e.dot(G[k] * e);
  };
  std::vector<double> chord0;  // chord compression of each segment at t = 0
  for (std::size_t k = 0; k < n; ++k) chord0.push_back(q0[k] + s_k(eta0, k));
  if (name == "top.displacement" || name == "bottom.displacement") {
    const bool top = name[0] == 't';
    return std::make_shared<CoupledStateOutput>(refs, [=](const std::vector<double>& x) {
      double u = x[nc + n];
      if (!top)
        for (std::size_t k = 0; k < n; ++k) u -= x[nc + k] + s_k(x, k) - chord0[k];
      return u;
    });
  }
  if (name == "shortening")
    return std::make_shared<CoupledStateOutput>(refs, [=](const std::vector<double>& x) {
      double s = 0;
      for (std::size_t k = 0; k < n; ++k) s += s_k(x, k);
      return s;
    });
  const auto kk = spec_.segment_stiffness;
  if (name == "axial_force")
    return std::make_shared<CoupledStateOutput>(refs, [=](const std::vector<double>& x) {
      double f = 0;
      for (std::size_t k = 0; k < n; ++k) f += kk[k] * x[nc + k];
      return f / static_cast<double>(n);
    });
  if (const auto k = parse_segment(name); k && *k <= n)
    return std::make_shared<BondVariableOutput>(spring_element(*k), BondVariableOutput::Which::Effort);
  return nullptr;
}

std::vector<std::string> AxialLateralCoupling::output_names(std::size_t segments) {
  return {"top.displacement",
          "top.velocity",
          "bottom.displacement",
          "bottom.velocity",
          "segment<k>.force (k = 1.." + std::to_string(segments) + ", compression positive)",
          "axial_force",
          "shortening"};
}

std::vector<std::string> AxialLateralCoupling::notes() const {
  double mass = 0, compliance = 0, length = 0;
  for (std::size_t k = 0; k < segments(); ++k) {
    mass += spec_.segment_mass[k];
    compliance += 1.0 / spec_.segment_stiffness[k];
    length += spec_.segment_length[k];
  }
  // Fixed-free rod: f1 = c / (4 L), c^2 = E A L / (rho A L) * L = L^2 (1/compliance) / mass.
  const double c = length * std::sqrt(1.0 / (compliance * mass));
  return {"axial DOFs of '" + owner_ + "': " + std::to_string(segments()) + " segments, axial stiffness " +
          format_number(1.0 / compliance) + " N/m, mass " + format_number(mass) + " kg, fixed-free f1 = " +
          format_number(c / (4 * length)) + " Hz; lateral deflection shortens the chord (coupling field of " +
          std::to_string(coordinates_.size()) + " coordinates)"};
}

std::vector<ParameterInfo> AxialLateralCoupling::parameters() {
  return {
      {"axial_segments", "1",
       "axial degrees of freedom: number of axial segments (0 = none: constant axial load, no ports top/bottom)", 0.0,
       0, 1000, false, true},
      {"axial_damping_per_length", "N*s/m^2", "axial viscous damping to ground per length (with axial_segments > 0)",
       0.0, 0, 1e300},
      {"top_end", "1",
       "override of the axial port type of 'top', as AxialRod's: 0 = mass, 1 = spring (massless end node); "
       "left out: resolved from the connection",
       std::nullopt, 0, 1, false, true, true},
      {"bottom_end", "1", "override of the axial port type of 'bottom', as top_end", std::nullopt, 0, 1, false, true,
       true},
      {"end_prestress", "1",
       "1 = the axial end nodes hold the static compression themselves (a constant force of the end segment's "
       "prestress on each end node): the parts at 'top' and 'bottom' pass the force change about the static state, "
       "as AxialRod, ShockSub and BitRock do; 0 = they supply the absolute compression",
       0.0, 0, 1, false, true},
  };
}

std::vector<PortInfo> AxialLateralCoupling::ports() {
  return {{"top", PortDomain::Axial, PortEnd::Either,
           "with axial_segments > 0 only: upper axial end node, a 1-junction as AxialRod's (flow = downward "
           "velocity, effort into the beam = compressive force); spring-type when what it connects to sets the "
           "velocity, else mass-type, as AxialRod's (top_end overrides). Unconnected: free end."},
          {"bottom", PortDomain::Axial, PortEnd::Either,
           "with axial_segments > 0 only: lower axial end node, as 'top' (bottom_end)"}};
}

std::vector<OutputInfo> AxialLateralCoupling::outputs() {
  return {
      {"top.displacement", "m",
       "axial_segments > 0 only: axial displacement of the top node (downward positive; axial_segments > 0)"},
      {"bottom.displacement", "m", "axial_segments > 0 only: axial displacement of the bottom node"},
      {"top.velocity", "m/s", "axial_segments > 0 only: axial velocity of the top node"},
      {"bottom.velocity", "m/s", "axial_segments > 0 only: axial velocity of the bottom node"},
      {"segment<k>.force", "N",
       "axial_segments > 0 only: total axial force of axial segment k (from the top), compression positive"},
      {"axial_force", "N", "axial_segments > 0 only: mean total axial compression over the segments"},
      {"shortening", "m",
       "axial_segments > 0 only: chord shortening by the lateral deflection, 1/2 int w'^2 ds (both planes)"},
  };
}

FeAxialInput read_axial_options(const ComponentArgs& a,
                                std::function<std::string(std::size_t plane, std::size_t n)> junction,
                                std::string field) {
  FeAxialInput in;
  in.segments = static_cast<std::size_t>(a.get("axial_segments"));
  in.modes = static_cast<std::size_t>(a.get("modes"));
  in.planes = static_cast<std::size_t>(a.get("planes"));
  in.damping_per_length = a.get("axial_damping_per_length");
  if (const auto v = a.find("top_end")) in.top_spring = *v == 1.0;
  if (const auto v = a.find("bottom_end")) in.bottom_spring = *v == 1.0;
  in.end_prestress = a.get("end_prestress") == 1.0;
  in.junction = std::move(junction);
  in.field = std::move(field);
  in.initial_mode = static_cast<std::size_t>(a.get("initial_mode"));
  in.initial_amplitude = a.get("initial_amplitude");
  return in;
}

FeAxial make_fe_axial_coupling(const std::string& owner, const SourceLocation& where, const FeAxialInput& in) {
  const fe::BeamModes& beam = *in.beam;
  const double L = beam.length(), h = L / static_cast<double>(in.segments);
  const auto N = static_cast<Eigen::Index>(in.modes), P = static_cast<Eigen::Index>(in.planes);
  AxialChainSpec chain;
  std::vector<Eigen::MatrixXd> G;
  Eigen::MatrixXd geometric = Eigen::MatrixXd::Zero(N, N);
  static constexpr double gx[3] = {-0.7745966692414834, 0.0, 0.7745966692414834}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  for (std::size_t k = 1; k <= in.segments; ++k) {
    const double hi = L - static_cast<double>(k - 1) * h, lo = k == in.segments ? 0.0 : L - static_cast<double>(k) * h;
    std::vector<double> cuts{lo, hi};
    for (double x : beam.nodes())
      if (x > lo && x < hi) cuts.push_back(x);
    for (double x : in.breakpoints)
      if (x > lo && x < hi) cuts.push_back(x);
    std::sort(cuts.begin(), cuts.end());
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(N, N);
    double compliance = 0, mass = 0, volume = 0;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double mid = 0.5 * (cuts[c] + cuts[c + 1]), half = 0.5 * (cuts[c + 1] - cuts[c]);
      if (half <= 0) continue;
      compliance += 2 * half / in.axial_stiffness(mid);
      mass += in.mass_per_length(mid) * 2 * half;
      if (in.area) volume += in.area(mid) * 2 * half;
      for (int q = 0; q < 3; ++q) {
        const double s = mid + half * gx[q];
        Eigen::VectorXd d(N);
        for (Eigen::Index n = 0; n < N; ++n) d(n) = beam.slope(static_cast<std::size_t>(n), s);
        g += gw[q] * half * d * d.transpose();
      }
    }
    for (const auto& [at, m] : in.point_masses)
      if (at >= lo && (at < hi || k == 1)) mass += m;
    chain.segment_length.push_back(hi - lo);
    chain.segment_stiffness.push_back(1.0 / compliance);
    chain.segment_mass.push_back(mass);
    if (in.area) chain.segment_volume.push_back(volume);
    chain.prestress.push_back(in.compression(0.5 * (lo + hi)));
    geometric += chain.prestress.back() * g;
    Eigen::MatrixXd both = Eigen::MatrixXd::Zero(P * N, P * N);
    for (Eigen::Index pl = 0; pl < P; ++pl) both.block(pl * N, pl * N, N, N) = g;
    G.push_back(std::move(both));
  }
  chain.node_load.assign(in.segments + 1, 0.0);
  for (std::size_t j = 1; j < in.segments; ++j) chain.node_load[j] = chain.prestress[j] - chain.prestress[j - 1];
  chain.damping_per_length = in.damping_per_length;
  chain.top_spring = in.top_spring;
  chain.bottom_spring = in.bottom_spring;
  chain.end_prestress = in.end_prestress;
  std::vector<LateralCoordinate> coords;
  for (std::size_t pl = 0; pl < in.planes; ++pl)
    for (std::size_t n = 1; n <= in.modes; ++n)
      coords.push_back({std::string(pl ? "y" : "x") + ".mode" + std::to_string(n), in.junction(pl, n), in.field,
                        pl * in.modes + n - 1, true, pl == 0 && n == in.initial_mode ? in.initial_amplitude : 0.0});
  return {AxialLateralCoupling(owner, where, std::move(chain), std::move(coords), std::move(G)), geometric};
}

}  // namespace drillbond::components
