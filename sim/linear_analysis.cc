#include "sim/linear_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "numerics/cancellation.h"
#include "numerics/eigenvalues.h"

namespace drillbond {

namespace {

// Refuses a dense analysis that cannot run: J and A are n x n doubles and LAPACK's dgeev copies A
// (so about 3 * 8 n^2 bytes and ~10 n^3 operations; 4001 states took 7 minutes here). Names the
// component owning most states: the text before the first '.' of the element id in state_name.
void check_dense_size(const OdeSystem& system, std::size_t n) {
  if (n <= kMaxDenseStates) return;
  std::map<std::string, std::size_t> per_component;
  for (std::size_t i = 0; i < n; ++i) {
    std::string id = system.state_name(i);
    if (const auto q = id.find('\''); q != std::string::npos) id = id.substr(q + 1);
    ++per_component[id.substr(0, id.find_first_of(".'"))];
  }
  const auto largest = std::max_element(per_component.begin(), per_component.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
  char size[64];
  std::snprintf(size, sizeof size, "%.3g GB", 8.0 * static_cast<double>(n) * static_cast<double>(n) / 1e9);
  throw std::length_error("linear analysis: " + std::to_string(n) + " states need dense " + std::to_string(n) + " x " +
                          std::to_string(n) + " matrices of " + size +
                          " each (three are held) and ~10 n^3 operations; at most " + std::to_string(kMaxDenseStates) +
                          " states are analysed. '" + largest->first + "' has " + std::to_string(largest->second) +
                          " of them: lower its segments, modes or elements_per_span");
}

// Holds every discontinuous switch (sign, step, a relation: OdeSystem::event_forceable) on the side the
// state is on, g = 0 counting as the g > 0 side, while the Jacobian is differenced: a jump then adds
// nothing to the quotient and the derivative of sign(x) at x = 0 is taken as 0, as in a regularised
// sign whose layer is thinner than any perturbation. Without it a central difference across sign(w) at
// w = 0 is a damper of 2 T_jump / 2h (7e13 N m s/rad for the stick-slip bit at rest) that sets the
// mode thresholds' scale. Kinks (abs, min, max) are differenced as they are: the mean of both slopes.
class HeldSwitches {
 public:
  HeldSwitches(OdeSystem& system, double t, const double* x) : system_(system) {
    const std::size_t m = system.event_count();
    if (m == 0) return;
    std::vector<double> g(m);
    system.event_functions(t, x, g.data());
    for (std::size_t k = 0; k < m; ++k) {
      if (!system.event_forceable(k)) continue;
      system.force_event_side(k, g[k] < 0 ? -1 : +1);
      held_.push_back(k);
    }
  }
  ~HeldSwitches() {
    for (std::size_t k : held_) system_.force_event_side(k, 0);
  }
  HeldSwitches(const HeldSwitches&) = delete;
  HeldSwitches& operator=(const HeldSwitches&) = delete;

 private:
  OdeSystem& system_;
  std::vector<std::size_t> held_;
};

}  // namespace

Linearization linearize(OdeSystem& system, double t, const Eigen::VectorXd& x) {
  const std::size_t n = system.state_size();
  if (static_cast<std::size_t>(x.size()) != n)
    throw std::invalid_argument("linearize: state vector has size " + std::to_string(x.size()) + ", system has " +
                                std::to_string(n) + " states");
  check_dense_size(system, n);
  // Row-major full Jacobian.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(n, n);
  Linearization lin;
  lin.analytic = n > 0 && system.analytic_jacobian(t, x.data(), J.data());
  if (!lin.analytic && n > 0) {
    const HeldSwitches held(system, t, x.data());
    Eigen::VectorXd xp = x, fp(n), fm(n);
    const double sqrt_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (std::size_t j = 0; j < n; ++j) {
      throw_if_cancelled("linearisation");  // one relaxed load per two RHS evaluations
      const double xj = x[j];
      const double h = sqrt_eps * std::max(1.0, std::fabs(xj));
      xp[j] = xj + h;
      const double hp = xp[j] - xj;  // the increment actually represented
      system.derivatives(t, xp.data(), fp.data());
      xp[j] = xj - h;
      const double hm = xj - xp[j];
      system.derivatives(t, xp.data(), fm.data());
      xp[j] = xj;
      J.col(j) = (fp - fm) / (hp + hm);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!system.is_quadrature_state(i)) lin.state_index.push_back(i);
  const auto r = static_cast<Eigen::Index>(lin.state_index.size());
  lin.A.resize(r, r);
  for (Eigen::Index a = 0; a < r; ++a) {
    throw_if_cancelled("linearisation");  // seconds for thousands of states (strided copy)
    for (Eigen::Index b = 0; b < r; ++b)
      lin.A(a, b) = J(static_cast<Eigen::Index>(lin.state_index[a]), static_cast<Eigen::Index>(lin.state_index[b]));
  }
  return lin;
}

Eigen::MatrixXd jacobian(OdeSystem& system, double t, const Eigen::VectorXd& x) { return linearize(system, t, x).A; }

const char* to_string(ModeKind kind) {
  switch (kind) {
    case ModeKind::Oscillatory: return "oscillatory";
    case ModeKind::Overdamped: return "overdamped";
    case ModeKind::Unstable: return "unstable";
    case ModeKind::Neutral: return "neutral";
  }
  return "?";
}

std::vector<Mode> modes_from_matrix(const Eigen::MatrixXd& A, double relative_tolerance) {
  return modes_from_matrix(A, ModeShapes::Omit, relative_tolerance);
}

std::vector<Mode> modes_from_matrix(const Eigen::MatrixXd& A, ModeShapes shapes, double relative_tolerance) {
  if (A.rows() != A.cols()) throw std::invalid_argument("modes_from_matrix: matrix must be square");
  std::vector<Mode> modes;
  if (A.rows() == 0) return modes;
  if (!A.allFinite()) throw std::invalid_argument("modes_from_matrix: matrix has non-finite entries");

  const double two_pi = 2 * std::numbers::pi;
  const double eps = std::numeric_limits<double>::epsilon();
  // The scale of the eigenvalues' rounding: the norm of A balanced per state. ||A|| itself mixes units
  // (a stiffness of 1e9 N/m next to 1/m = 1e-2 1/kg gives 1e9) and hid a soft mode at 0.3 rad/s
  // next to a stiff one at 3e3 rad/s as "neutral"; the balanced norm is ~3e3 there.
  const double scale = std::max(balanced_norm(A), std::numeric_limits<double>::min());
  // tol: real parts / imaginary parts below this are treated as zero.
  const double tol = relative_tolerance * scale;
  // tol_zero: |lambda| below this is a neutral (rigid-body / integrator) mode. A defective zero
  // eigenvalue (free rigid-body mode: Jordan block) is computed as +-O(sqrt(eps*|A|)).
  const double tol_zero = std::max(tol, 10 * std::sqrt(eps * scale));

  throw_if_cancelled("eigen-analysis");
  const bool with_shapes = shapes == ModeShapes::Compute;
  const GeneralEigen eig = with_shapes ? general_eigen(A, "modes_from_matrix")
                                       : GeneralEigen{general_eigenvalues(A, "modes_from_matrix"), {}};
  const Eigen::VectorXcd& ev = eig.values;
  throw_if_cancelled("eigen-analysis");
  const auto shape_of = [&](Eigen::Index i) {
    return with_shapes ? Eigen::VectorXcd(eig.vectors.col(i)) : Eigen::VectorXcd();
  };

  std::vector<std::pair<double, Eigen::Index>> reals;  // value, column of the eigenvector
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const std::complex<double> l = ev[i];
    if (std::fabs(l.imag()) <= tol) {
      reals.emplace_back(l.real(), i);
      continue;
    }
    if (l.imag() < 0) continue;  // the conjugate partner represents the pair
    Mode md;
    md.eigenvalue = l;
    md.oscillatory = true;
    const double mag = std::abs(l);
    md.frequency_hz = mag / two_pi;
    md.damping_ratio = -l.real() / mag;
    md.kind = l.real() > tol ? ModeKind::Unstable : (mag <= tol_zero ? ModeKind::Neutral : ModeKind::Oscillatory);
    md.shape = shape_of(i);
    modes.push_back(md);
  }

  // Real eigenvalues. A pair +a, -a (undamped mode with negative stiffness, i.e. buckled) becomes a
  // single Unstable entry with eigenvalue +a; the -a partner is merged into it.
  std::sort(reals.begin(), reals.end());
  std::vector<bool> used(reals.size(), false);
  for (std::size_t i = 0; i < reals.size(); ++i) {
    const double l = reals[i].first;
    if (l <= tol_zero) continue;
    // Find an unused -a partner.
    std::size_t best = reals.size();
    double best_err = 0;
    for (std::size_t j = 0; j < reals.size(); ++j) {
      if (used[j] || reals[j].first >= -tol_zero) continue;
      const double err = std::fabs(reals[j].first + l);
      if (err <= 1e-6 * l + tol && (best == reals.size() || err < best_err)) {
        best = j;
        best_err = err;
      }
    }
    if (best != reals.size()) used[best] = true;
  }
  for (std::size_t i = 0; i < reals.size(); ++i) {
    if (used[i]) continue;
    const double l = reals[i].first;
    Mode md;
    md.eigenvalue = {l, 0.0};
    md.oscillatory = false;
    md.frequency_hz = std::fabs(l) / two_pi;
    if (std::fabs(l) <= tol_zero) {
      md.kind = ModeKind::Neutral;
      md.damping_ratio = 0;
    } else if (l > 0) {
      md.kind = ModeKind::Unstable;
      md.damping_ratio = -1;
    } else {
      md.kind = ModeKind::Overdamped;
      md.damping_ratio = 1;
    }
    md.shape = shape_of(reals[i].second);
    modes.push_back(md);
  }

  std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    if (a.frequency_hz != b.frequency_hz) return a.frequency_hz < b.frequency_hz;
    return a.eigenvalue.real() > b.eigenvalue.real();
  });
  return modes;
}

}  // namespace drillbond
