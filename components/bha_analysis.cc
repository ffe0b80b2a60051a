#include "components/bha_analysis.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace drillbond::components {

namespace {

using Index = Eigen::Index;
constexpr double kInf = std::numeric_limits<double>::infinity();

Index bha_index(std::size_t i) { return static_cast<Index>(i); }

std::size_t bha_node_at(const std::vector<double>& nodes, double s) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (std::fabs(nodes[i] - s) < std::fabs(nodes[best] - s)) best = i;
  return best;
}

// EI w'' and EI w''' at every node from a nodal vector (w, theta per node): Hermite derivatives at
// the element ends, averaged over the elements that meet at a node.
template <class Vector>
void bha_internal_forces(const Bha& bha, const std::vector<double>& nodes, const Vector& u,
                         std::vector<typename Vector::Scalar>& moment, std::vector<typename Vector::Scalar>& shear) {
  using T = typename Vector::Scalar;
  const std::size_t nn = nodes.size();
  moment.assign(nn, T(0));
  shear.assign(nn, T(0));
  std::vector<int> count(nn, 0);
  for (std::size_t e = 0; e + 1 < nn; ++e) {
    const double l = nodes[e + 1] - nodes[e];
    const double EI = bha.layout().section_at(nodes[e] + 0.5 * l).beam.bending_stiffness;
    const Index i = bha_index(2 * e);
    const T w1 = u(i), t1 = u(i + 1), w2 = u(i + 2), t2 = u(i + 3);
    const T c0 = (-6.0 * w1 - 4.0 * l * t1 + 6.0 * w2 - 2.0 * l * t2) / (l * l);
    const T c1 = (6.0 * w1 + 2.0 * l * t1 - 6.0 * w2 + 4.0 * l * t2) / (l * l);
    const T c3 = (12.0 * w1 + 6.0 * l * t1 - 12.0 * w2 + 6.0 * l * t2) / (l * l * l);
    moment[e] += EI * c0;
    moment[e + 1] += EI * c1;
    shear[e] += EI * c3;
    shear[e + 1] += EI * c3;
    ++count[e];
    ++count[e + 1];
  }
  for (std::size_t i = 0; i < nn; ++i) {
    moment[i] /= static_cast<double>(count[i]);
    shear[i] /= static_cast<double>(count[i]);
  }
}

// Radial clearance at every node: the body's to the wall, a contact stabilizer's own at its node;
// infinite when the hole diameter is not known.
std::vector<double> bha_clearances(const Bha& bha, const std::vector<double>& nodes) {
  const auto& lay = bha.layout();
  std::vector<double> c(nodes.size(), kInf);
  if (!(lay.hole_diameter > 0)) return c;
  for (std::size_t i = 0; i < nodes.size(); ++i) c[i] = std::max(0.0, lay.wall_clearance(nodes[i]));
  if (lay.bit_diameter > 0) c[0] = std::max(0.0, 0.5 * (lay.hole_diameter - lay.bit_diameter));
  for (const auto& st : lay.stabilizers)
    for (const auto& contact : st.contacts()) {
      const std::size_t i = bha_node_at(nodes, contact.second);
      c[i] = std::min(c[i], std::max(0.0, st.clearance));
    }
  return c;
}

// With the drive torque T the planes couple (docs/components/Bha.md, "Torque"): + A y in the x
// equations and - A x in the y ones (A = torque_matrix(T)), so in the whirl coordinate z = x + i y
// M z'' + (K - i A) z = F_x + i F_y, one complex problem of one plane's size. Its modes are those of
// (K - i A) Z = w^2 M Z: twisted (complex) shapes whose deflection is the whirl radius |Z|.
//
// The lowest of them by shift-invert: the Krylov space of (K - i A - sigma M)^-1 M (one sparse LU of
// the banded matrix, then a solve per vector) holds the eigenvectors nearest the shift sigma first;
// Rayleigh-Ritz on it (the small dense pencil V^H (K - i A) V, V^H M V) gives them to the residual
// tolerance, and the space grows until the wanted ones pass it (Saad, "Numerical Methods for Large
// Eigenvalue Problems", 2011, ch. 4 and 8). sigma lies below the untorqued lowest w^2, which the torque
// lowers, so the nearest ones are the lowest.
struct BhaComplexModes {
  std::vector<std::complex<double>> omega_squared;  // ascending real part
  std::vector<Eigen::VectorXcd> vectors;            // over the free dofs
};

BhaComplexModes bha_torque_modes(const Bha& bha, std::size_t count) {
  using Complex = std::complex<double>;
  using SparseC = Eigen::SparseMatrix<Complex>;
  const auto& beam = bha.beam();
  const auto& free = beam.free_dofs();
  const Index nf = bha_index(free.size());
  const Eigen::MatrixXd A = beam.torque_matrix(bha.torque());
  const Eigen::MatrixXd& K = beam.stiffness_matrix();
  const Eigen::MatrixXd& M = beam.mass_matrix();
  // Hermite elements couple neighbouring nodes only: every nonzero lies within 3 dofs of the diagonal.
  std::vector<Eigen::Triplet<Complex>> kt, mt;
  for (Index i = 0; i < nf; ++i)
    for (Index j = std::max<Index>(0, i - 4); j < std::min<Index>(nf, i + 5); ++j) {
      const Index a = free[static_cast<std::size_t>(i)], b = free[static_cast<std::size_t>(j)];
      if (K(a, b) != 0.0 || A(a, b) != 0.0) kt.emplace_back(i, j, Complex(K(a, b), -A(a, b)));
      if (M(a, b) != 0.0) mt.emplace_back(i, j, Complex(M(a, b), 0.0));
    }
  SparseC Kz(nf, nf), Mz(nf, nf);
  Kz.setFromTriplets(kt.begin(), kt.end());
  Mz.setFromTriplets(mt.begin(), mt.end());
  const std::size_t wanted = std::min<std::size_t>(count, static_cast<std::size_t>(nf));
  const double lowest = beam.omega_squared(0);
  const double scale = std::max(std::fabs(lowest), 1e-2 * std::fabs(beam.omega_squared(beam.size() - 1)));
  const double sigma = lowest - 0.5 * std::max(scale, 1e-12);
  Eigen::SparseLU<SparseC> lu;
  lu.compute(SparseC(Kz - Complex(sigma, 0.0) * Mz));
  if (lu.info() != Eigen::Success) throw std::runtime_error(bha.id() + ": the torque-coupled shift-invert LU failed");

  // Arnoldi on Op = (K - i A - sigma M)^-1 M: basis V (orthonormal), images W = Op V, the projection
  // H = V^H W has eigenvalues nu = 1 / (w^2 - sigma). Only LU solves enter H, no product with the
  // stiff K (whose rounding would be ~1e-16 of the largest w^2, 1e12 for short elements).
  std::vector<Eigen::VectorXcd> basis, images;
  const auto extend = [&](Eigen::VectorXcd x) {
    for (int pass = 0; pass < 2; ++pass)  // Gram-Schmidt twice: orthogonal to rounding
      for (const auto& b : basis) x -= b * b.dot(x);
    const double n = x.norm();
    if (!(n > 1e-13 * std::sqrt(static_cast<double>(nf)))) return false;  // invariant: every reachable mode is in
    basis.push_back(x / n);
    images.push_back(lu.solve(Mz * basis.back()));
    return true;
  };
  // A start vector with every mode in it (no symmetry of the layout can cancel one).
  Eigen::VectorXcd start(nf);
  for (Index i = 0; i < nf; ++i) start(i) = Complex(1.0 + 0.37 * std::sin(1.3 * static_cast<double>(i)), 0.0);
  bool invariant = !extend(start);
  BhaComplexModes out;
  for (std::size_t size = std::min<std::size_t>(static_cast<std::size_t>(nf), 2 * wanted + 10);;
       size = std::min<std::size_t>(static_cast<std::size_t>(nf), size + 10)) {
    while (basis.size() < size && !invariant) invariant = !extend(images.back());
    const Index m = bha_index(basis.size());
    Eigen::MatrixXcd V(nf, m), W(nf, m);
    for (Index k = 0; k < m; ++k) {
      V.col(k) = basis[static_cast<std::size_t>(k)];
      W.col(k) = images[static_cast<std::size_t>(k)];
    }
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(V.adjoint() * W);
    if (es.info() != Eigen::Success) throw std::runtime_error(bha.id() + ": the torque-coupled eigen-solve failed");
    std::vector<Complex> w2(static_cast<std::size_t>(m));
    std::vector<Index> order(static_cast<std::size_t>(m));
    for (Index i = 0; i < m; ++i) {
      const Complex nu = es.eigenvalues()(i);
      w2[static_cast<std::size_t>(i)] = std::abs(nu) > 0 ? sigma + 1.0 / nu : Complex(kInf, 0.0);
      order[static_cast<std::size_t>(i)] = i;
    }
    std::sort(order.begin(), order.end(), [&](Index a, Index b) {
      return w2[static_cast<std::size_t>(a)].real() < w2[static_cast<std::size_t>(b)].real();
    });
    out = {};
    bool converged = true;
    for (std::size_t k = 0; k < std::min<std::size_t>(wanted, order.size()); ++k) {
      const Index j = order[k];
      const Complex nu = es.eigenvalues()(j);
      const Eigen::VectorXcd y = es.eigenvectors().col(j), z = V * y;
      // Residual of the inverted problem, |Op z - nu z| / (|nu| |z|): 1e-10 is that of w^2 - sigma.
      if ((W * y - nu * z).norm() > 1e-10 * std::abs(nu) * z.norm()) converged = false;
      out.omega_squared.push_back(w2[static_cast<std::size_t>(j)]);
      out.vectors.push_back(z);
    }
    if ((converged && out.omega_squared.size() == wanted) || invariant || size == static_cast<std::size_t>(nf))
      return out;
  }
}

std::vector<BhaModeShape> bha_torque_mode_shapes(const Bha& bha, std::size_t count) {
  using Complex = std::complex<double>;
  const auto& beam = bha.beam();
  const auto& free = beam.free_dofs();
  const Index nf = bha_index(free.size()), nd = beam.mass_matrix().rows();
  const BhaComplexModes modes = bha_torque_modes(bha, count);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(nd);
  for (Index i = 0; i < nd; i += 2) r(i) = 1.0;
  const Eigen::VectorXd Mr = beam.mass_matrix() * r;
  std::vector<BhaModeShape> out;
  for (std::size_t k = 0; k < modes.vectors.size(); ++k) {
    const Complex w2 = modes.omega_squared[k];
    Eigen::VectorXcd z = Eigen::VectorXcd::Zero(nd);
    for (Index i = 0; i < nf; ++i) z(free[static_cast<std::size_t>(i)]) = modes.vectors[k](i);
    Index at = 0;
    for (Index i = 0; i < nd; i += 2)
      if (std::abs(z(i)) > std::abs(z(at))) at = i;
    z /= z(at);  // max whirl radius 1, real there
    BhaModeShape m;
    m.frequency_hz = (w2.real() >= 0 ? 1.0 : -1.0) * std::sqrt(std::fabs(w2.real())) / (2.0 * kPi);
    const Complex gamma = z.dot(Mr.cast<Complex>());  // z^H M r
    m.participation = std::norm(gamma) / (z.dot(beam.mass_matrix().cast<Complex>() * z).real() * beam.total_mass());
    for (Index i = 0; i < nd; i += 2) m.deflection.push_back(std::abs(z(i)));
    std::vector<Complex> moment, shear;
    bha_internal_forces(bha, beam.nodes(), z, moment, shear);
    for (const Complex& v : moment) m.moment.push_back(std::abs(v));
    m.vector = std::move(z);
    out.push_back(std::move(m));
  }
  return out;
}

// For each current shape the previous one it continues: largest MAC first, each previous shape once.
template <class Vector>
std::vector<std::size_t> bha_track_by_mac(const std::vector<Vector>& previous, const std::vector<Vector>& current,
                                          const Eigen::MatrixXd& M) {
  struct Candidate {
    double mac;
    std::size_t cur, prev;
  };
  std::vector<Candidate> all;
  for (std::size_t c = 0; c < current.size(); ++c)
    for (std::size_t p = 0; p < previous.size(); ++p)
      all.push_back({modal_assurance(current[c], previous[p], M), c, p});
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.mac > b.mac; });
  std::vector<std::size_t> out(current.size(), std::numeric_limits<std::size_t>::max());
  std::vector<bool> taken(previous.size(), false);
  for (const auto& c : all)
    if (out[c.cur] == std::numeric_limits<std::size_t>::max() && !taken[c.prev]) {
      out[c.cur] = c.prev;
      taken[c.prev] = true;
    }
  // Shapes beyond the previous list continue as new modes, numbered after it.
  std::size_t next = previous.size();
  for (auto& o : out)
    if (o == std::numeric_limits<std::size_t>::max()) o = next++;
  return out;
}

// The static solve with the drive torque T (docs/components/Bha.md, "Static"): the planes couple as in
// the modes, [[K, A], [-A, K]] [x; y] = [f; 0] + R, so the BHA leaves the plane of the inclination and
// a node on the wall touches it at an angle theta: (x, y) = c (cos theta, sin theta), the reaction
// along the radius (a frictionless wall). Per active set and angles the problem is linear: the node's
// radial displacement is c, its tangential t free (u = T q + u0, the reduced system T^T S T q =
// T^T (f - S u0)); theta then moves by atan(t / c) onto the circle until t vanishes. Contacts are added
// where |(x, y)| passes the clearance and released where the wall would pull, as in the planar solve.
struct BhaTwoPlaneStatic {
  Eigen::VectorXd x, y, Rx, Ry;  // nodal vectors (w, theta per node) of both planes, reactions on the BHA
  std::vector<double> angle;     // contact angle per node (valid where on_wall)
  std::vector<bool> on_wall;
  int iterations = 0;
};

BhaTwoPlaneStatic bha_static_with_torque(const Bha& bha, const Eigen::VectorXd& f, const std::vector<bool>& held,
                                         const std::vector<double>& gap, int max_iterations) {
  const auto& beam = bha.beam();
  const Index nd = beam.stiffness_matrix().rows();
  const std::size_t nn = static_cast<std::size_t>(nd / 2);
  const Eigen::MatrixXd& K = beam.stiffness_matrix();
  const Eigen::MatrixXd A = beam.torque_matrix(bha.torque());
  double diag = 0;
  for (Index i = 0; i < nd; ++i) diag = std::max(diag, std::fabs(K(i, i)));
  std::vector<Eigen::Triplet<double>> st;
  for (Index i = 0; i < nd; ++i)
    for (Index j = std::max<Index>(0, i - 4); j < std::min<Index>(nd, i + 5); ++j) {
      if (K(i, j) != 0.0) st.emplace_back(i, j, K(i, j)), st.emplace_back(nd + i, nd + j, K(i, j));
      if (A(i, j) != 0.0) st.emplace_back(i, nd + j, A(i, j)), st.emplace_back(nd + i, j, -A(i, j));
    }
  Eigen::SparseMatrix<double> S(2 * nd, 2 * nd);
  S.setFromTriplets(st.begin(), st.end());
  Eigen::VectorXd f2 = Eigen::VectorXd::Zero(2 * nd);
  f2.head(nd) = f;
  const double load = std::max(f.cwiseAbs().sum(), 1e-300);
  const double gap_scale = std::max(1e-6, *std::min_element(gap.begin(), gap.end()));

  BhaTwoPlaneStatic out;
  out.angle.assign(nn, 0.0);
  out.on_wall.assign(nn, false);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2 * nd), R;
  // The wall's push lambda per node (its reaction is -lambda (cos, sin)): as the node moves along the
  // wall by t the reaction turns with it, a tangential stiffness lambda / c that makes the angle update
  // a Newton step (without it the angles of a long contact region drift instead of converging).
  std::vector<double> pressure(nn, 0.0);
  const auto update_pressure = [&] {
    for (std::size_t node = 0; node < nn; ++node) {
      const Index i = bha_index(2 * node);
      pressure[node] = out.on_wall[node]
                           ? std::max(0.0, -(R(i) * std::cos(out.angle[node]) + R(nd + i) * std::sin(out.angle[node])))
                           : 0.0;
    }
  };
  for (out.iterations = 1;; ++out.iterations) {
    if (out.iterations > max_iterations)
      throw std::runtime_error("component '" + bha.id() +
                               "': the static contact iteration with torque did not settle in " +
                               std::to_string(max_iterations) + " steps");
    // Columns of T: each free dof of either plane, one tangential dof per node on the wall.
    std::vector<Eigen::Triplet<double>> tt, turning;
    Eigen::VectorXd u0 = Eigen::VectorXd::Zero(2 * nd);
    Index q = 0;
    for (Index i = 0; i < nd; ++i) {
      const std::size_t node = static_cast<std::size_t>(i / 2);
      if (held[static_cast<std::size_t>(i)]) continue;
      if (i % 2 == 0 && out.on_wall[node]) {
        const double c = std::cos(out.angle[node]), s = std::sin(out.angle[node]);
        u0(i) = gap[node] * c;
        u0(nd + i) = gap[node] * s;
        tt.emplace_back(i, q, -s);
        tt.emplace_back(nd + i, q, c);
        if (pressure[node] > 0) turning.emplace_back(q, q, pressure[node] / gap[node]);
        ++q;
        continue;
      }
      tt.emplace_back(i, q++, 1.0);
      tt.emplace_back(nd + i, q++, 1.0);
    }
    if (q > 0) {
      Eigen::SparseMatrix<double> T(2 * nd, q);
      T.setFromTriplets(tt.begin(), tt.end());
      const Eigen::SparseMatrix<double> Tt = T.transpose();
      Eigen::SparseMatrix<double> reduced = Tt * S * T;
      Eigen::SparseMatrix<double> hold(q, q);  // holds a rigid mechanism (free top, no contact yet) at rest
      hold.setIdentity();
      reduced += 1e-12 * diag * hold;
      Eigen::SparseMatrix<double> wall_turning(q, q);
      wall_turning.setFromTriplets(turning.begin(), turning.end());
      reduced += wall_turning;
      Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
      lu.compute(reduced);
      if (lu.info() != Eigen::Success)
        throw std::runtime_error("component '" + bha.id() + "': the static stiffness matrix with torque is singular");
      const Eigen::VectorXd rhs = Tt * (f2 - S * u0);
      u = T * lu.solve(rhs) + u0;
    } else {
      u = u0;
    }
    R = S * u - f2;
    update_pressure();
    // A contact the wall would pull is released first (the worst one at a time): its angle has no
    // equilibrium to converge to.
    std::size_t worst = nn;
    double wrong = 1e-9 * load;
    for (std::size_t node = 0; node < nn; ++node) {
      if (!out.on_wall[node]) continue;
      const Index i = bha_index(2 * node);
      const double outward = R(i) * std::cos(out.angle[node]) + R(nd + i) * std::sin(out.angle[node]);
      if (outward > wrong) wrong = outward, worst = node;
    }
    if (worst != nn) {
      out.on_wall[worst] = false;
      continue;
    }
    // Each wall node's angle moves onto the circle through its tangential displacement.
    bool moved = false;
    for (std::size_t node = 0; node < nn; ++node)
      if (out.on_wall[node]) {
        const Index i = bha_index(2 * node);
        const double c = std::cos(out.angle[node]), s = std::sin(out.angle[node]);
        const double t = -s * u(i) + c * u(nd + i);
        if (std::fabs(t) > 1e-9 * gap_scale) moved = true;
        out.angle[node] += std::atan2(t, gap[node]);
      }
    if (moved) continue;
    bool added = false;
    for (std::size_t node = 0; node < nn; ++node) {
      const Index i = bha_index(2 * node);
      if (out.on_wall[node] || held[2 * node]) continue;
      if (std::hypot(u(i), u(nd + i)) > gap[node] + 1e-9 * gap_scale) {
        out.on_wall[node] = true;
        out.angle[node] = std::atan2(u(nd + i), u(i));
        added = true;
      }
    }
    if (!added) break;
  }
  out.x = u.head(nd);
  out.y = u.tail(nd);
  out.Rx = R.head(nd);
  out.Ry = R.tail(nd);
  return out;
}

}  // namespace

double modal_assurance(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::MatrixXd& M) {
  const double ab = a.dot(M * b), aa = a.dot(M * a), bb = b.dot(M * b);
  return aa > 0 && bb > 0 ? ab * ab / (aa * bb) : 0.0;
}

double modal_assurance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, const Eigen::MatrixXd& M) {
  const auto times_M = [&](const Eigen::VectorXcd& x) -> Eigen::VectorXcd {
    return (M * x.real()).cast<std::complex<double>>() + std::complex<double>(0, 1) * (M * x.imag());
  };
  const double ab = std::norm(a.dot(times_M(b))), aa = a.dot(times_M(a)).real(), bb = b.dot(times_M(b)).real();
  return aa > 0 && bb > 0 ? ab / (aa * bb) : 0.0;
}

std::vector<std::size_t> track_modes(const std::vector<Eigen::VectorXd>& previous,
                                     const std::vector<Eigen::VectorXd>& current, const Eigen::MatrixXd& M) {
  return bha_track_by_mac(previous, current, M);
}

std::vector<std::size_t> track_modes(const std::vector<Eigen::VectorXcd>& previous,
                                     const std::vector<Eigen::VectorXcd>& current, const Eigen::MatrixXd& M) {
  return bha_track_by_mac(previous, current, M);
}

std::vector<std::pair<std::size_t, std::size_t>> pair_planes(const std::vector<double>& frequencies,
                                                             const std::vector<Eigen::VectorXd>& vectors,
                                                             const Eigen::MatrixXd& M, double tolerance) {
  const Index n = M.rows();
  std::vector<Eigen::VectorXd> dominant;
  for (const auto& v : vectors) {
    const Eigen::VectorXd x = v.head(n), y = v.tail(n);
    dominant.push_back(x.dot(M * x) >= y.dot(M * y) ? x : y);
  }
  std::vector<bool> used(vectors.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    std::size_t partner = i;
    double best = 0.99;
    for (std::size_t j = i + 1; j < vectors.size(); ++j) {
      if (used[j]) continue;
      const double scale = std::max(std::fabs(frequencies[i]), std::fabs(frequencies[j]));
      if (std::fabs(frequencies[i] - frequencies[j]) > tolerance * scale) continue;
      const double mac = modal_assurance(dominant[i], dominant[j], M);
      if (mac > best) {
        best = mac;
        partner = j;
      }
    }
    used[partner] = true;
    out.emplace_back(i, partner);
  }
  return out;
}

std::vector<BhaModeShape> bha_mode_shapes(const Bha& bha, std::size_t count) {
  if (bha.torque() != 0.0) return bha_torque_mode_shapes(bha, count);
  const auto& beam = bha.beam();
  std::vector<BhaModeShape> out;
  for (std::size_t k = 0; k < std::min(count, beam.size()); ++k) {
    BhaModeShape m;
    m.frequency_hz = beam.frequency_hz(k);
    m.participation = beam.participation(k);
    const Eigen::VectorXd v = beam.vector(k);
    for (std::size_t i = 0; i < beam.nodes().size(); ++i) m.deflection.push_back(v(bha_index(2 * i)));
    std::vector<double> shear;
    bha_internal_forces(bha, beam.nodes(), v, m.moment, shear);
    m.vector = v.cast<std::complex<double>>();
    out.push_back(std::move(m));
  }
  return out;
}

BhaForcedResponse bha_forced_response(const Bha& bha, double rpm_from, double rpm_to, std::size_t count) {
  const auto& beam = bha.beam();
  const auto& lay = bha.layout();
  const std::vector<double>& nodes = beam.nodes();
  const std::size_t nn = nodes.size();
  const Index nd = bha_index(2 * nn);
  const auto& free = beam.free_dofs();
  const Index nf = bha_index(free.size());
  const Eigen::MatrixXd& K = beam.stiffness_matrix();
  const Eigen::MatrixXd& M = beam.mass_matrix();
  const std::complex<double> structural(1.0, 2.0 * bha.damping_ratio());

  BhaForcedResponse r;
  r.nodes = nodes;
  r.clearance = bha_clearances(bha, nodes);
  std::vector<Index> support_dof;
  if (lay.bit != fe::EndCondition::Free) {
    r.supports.push_back("bit");
    r.support_position.push_back(0.0);
    support_dof.push_back(0);
  }
  for (const auto& st : lay.stabilizers)
    if (st.pinned)
      for (const auto& [name, s] : st.contacts()) {
        r.supports.push_back(name);
        r.support_position.push_back(s);
        support_dof.push_back(bha_index(2 * bha_node_at(nodes, s)));
      }
  if (lay.top != fe::EndCondition::Free) {
    r.supports.push_back("top");
    r.support_position.push_back(lay.length());
    support_dof.push_back(nd - 2);
  }
  // Unbalance m e per node.
  Eigen::VectorXd unbalance = Eigen::VectorXd::Zero(nd);
  for (const auto& s : lay.sections)
    if (s.unbalance > 0) unbalance(bha_index(2 * bha_node_at(nodes, s.bottom + 0.5 * s.length))) += s.unbalance;
  for (const auto& m : lay.masses)
    if (m.unbalance > 0) unbalance(bha_index(2 * bha_node_at(nodes, m.position))) += m.unbalance;

  // Steady amplitude vector of one plane at circular frequency w under nodal force amplitudes f.
  // The beam matrices are banded: a sparse LU with the pattern analysed once keeps a 231-speed
  // sweep of a several-hundred-node BHA to well under a second (a dense LU per speed took ~70 ms).
  using SparseC = Eigen::SparseMatrix<std::complex<double>>;
  // With torque the whirl coordinate z = x + i y carries both planes: K - i A (bha_torque_mode_shapes).
  const Eigen::MatrixXd A = bha.torque() != 0.0 ? beam.torque_matrix(bha.torque()) : Eigen::MatrixXd::Zero(nd, nd);
  struct Entry {
    Index row, col;
    double k, m, a;
  };
  const auto nonzeros = [&](const std::vector<Index>& dofs) {
    std::vector<Entry> out;
    const Index n = bha_index(dofs.size());
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) {
        const Index a = dofs[static_cast<std::size_t>(i)], c = dofs[static_cast<std::size_t>(j)];
        if (K(a, c) != 0.0 || M(a, c) != 0.0 || A(a, c) != 0.0) out.push_back({i, j, K(a, c), M(a, c), A(a, c)});
      }
    return out;
  };
  std::vector<Index> all_dofs(static_cast<std::size_t>(nd));
  for (Index i = 0; i < nd; ++i) all_dofs[static_cast<std::size_t>(i)] = i;
  const std::vector<Entry> free_entries = nonzeros(free), all_entries = nonzeros(all_dofs);
  // forward: z ~ e^{i w t} (structural damping K (1 + 2 i zeta)); backward: e^{-i w t}, K (1 - 2 i zeta).
  const auto dynamic_stiffness = [&](const std::vector<Entry>& entries, Index n, double w, bool forward = true) {
    const std::complex<double> damped = forward ? structural : std::conj(structural);
    std::vector<Eigen::Triplet<std::complex<double>>> t;
    t.reserve(entries.size());
    for (const Entry& e : entries)
      t.emplace_back(e.row, e.col, e.k * damped - std::complex<double>(0.0, e.a) - w * w * e.m);
    SparseC A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    return A;
  };
  Eigen::SparseLU<SparseC> lu;
  lu.analyzePattern(dynamic_stiffness(free_entries, nf, 1.0));
  const auto respond = [&](double w, const Eigen::VectorXd& f, bool forward) {
    const SparseC D = dynamic_stiffness(free_entries, nf, w, forward);
    lu.factorize(D);
    if (lu.info() != Eigen::Success)
      throw std::runtime_error(bha.id() + ": forced response: singular dynamic stiffness at " +
                               std::to_string(w / (2.0 * kPi)) + " Hz");
    Eigen::VectorXcd b(nf);
    for (Index i = 0; i < nf; ++i) b(i) = f(free[static_cast<std::size_t>(i)]);
    const Eigen::VectorXcd x = lu.solve(b);
    Eigen::VectorXcd u = Eigen::VectorXcd::Zero(nd);
    for (Index i = 0; i < nf; ++i) u(free[static_cast<std::size_t>(i)]) = x(i);
    const Eigen::VectorXcd reaction =
        dynamic_stiffness(all_entries, nd, w, forward) * u - f.cast<std::complex<double>>();
    return std::make_pair(u, reaction);
  };
  for (std::size_t k = 0; k < count; ++k) {
    const double rpm = count == 1 ? rpm_from : rpm_from + (rpm_to - rpm_from) * static_cast<double>(k) / (count - 1);
    const double Omega = rpm * 2.0 * kPi / 60.0;
    std::vector<double> defl(nn, 0.0), mom(nn, 0.0), side(support_dof.size(), 0.0);
    const auto accumulate = [&](double w, const Eigen::VectorXd& f, bool forward) {
      if (f.cwiseAbs().maxCoeff() == 0.0) return;
      const auto [u, reaction] = respond(w, f, forward);
      std::vector<std::complex<double>> m, v;
      bha_internal_forces(bha, nodes, u, m, v);
      for (std::size_t i = 0; i < nn; ++i) {
        defl[i] += std::abs(u(bha_index(2 * i)));
        mom[i] += std::abs(m[i]);
      }
      for (std::size_t j = 0; j < support_dof.size(); ++j) side[j] += std::abs(reaction(support_dof[j]));
    };
    accumulate(Omega, unbalance * Omega * Omega, true);  // the unbalance whirls forward, x to y
    if (bha.bit_force() > 0) {
      // A force along x, F cos(w t) = F/2 (e^{i w t} + e^{-i w t}) in z: without torque both halves give
      // the one-plane response; with it they differ, and their amplitudes add.
      Eigen::VectorXd f = Eigen::VectorXd::Zero(nd);
      f(0) = bha.bit_force();
      if (bha.torque() == 0.0) {
        accumulate(bha.bit_force_order() * Omega, f, true);
      } else {
        accumulate(bha.bit_force_order() * Omega, 0.5 * f, true);
        accumulate(bha.bit_force_order() * Omega, 0.5 * f, false);
      }
    }
    std::vector<double> stress(nn, 0.0);
    for (std::size_t i = 0; i < nn; ++i) {
      const auto& sec = lay.section_at(nodes[i]);
      const double I = kPi * (std::pow(sec.outer_diameter, 4) - std::pow(sec.inner_diameter, 4)) / 64.0;
      stress[i] = mom[i] * 0.5 * sec.outer_diameter / I;
    }
    r.rpm.push_back(rpm);
    r.deflection.push_back(std::move(defl));
    r.moment.push_back(std::move(mom));
    r.stress.push_back(std::move(stress));
    r.side_force.push_back(std::move(side));
  }
  return r;
}

std::vector<RpmBand> rpm_window(const BhaForcedResponse& r, double side_force_limit, double stress_limit) {
  std::vector<RpmBand> bands;
  for (std::size_t k = 0; k < r.rpm.size(); ++k) {
    std::string reason;
    for (std::size_t i = 0; i < r.nodes.size() && reason.empty(); ++i)
      if (r.deflection[k][i] > 0 && r.deflection[k][i] >= r.clearance[i])
        reason = "deflection reaches the clearance at " + format_number(r.nodes[i], 4) + " m";
    for (std::size_t j = 0; j < r.supports.size() && reason.empty(); ++j)
      if (side_force_limit > 0 && r.side_force[k][j] > side_force_limit)
        reason = "side force at " + r.supports[j] + " above the limit";
    for (std::size_t i = 0; i < r.nodes.size() && reason.empty(); ++i)
      if (stress_limit > 0 && r.stress[k][i] > stress_limit)
        reason = "bending stress above the limit at " + format_number(r.nodes[i], 4) + " m";
    const bool safe = reason.empty();
    if (bands.empty() || bands.back().safe != safe) bands.push_back({r.rpm[k], r.rpm[k], safe, reason});
    else bands.back().to = r.rpm[k];
  }
  return bands;
}

BhaStatic bha_static(const Bha& bha) {
  const auto& lay = bha.layout();
  if (!(lay.hole_diameter > 0))
    throw std::runtime_error("component '" + bha.id() +
                             "': the static solve needs the hole: give hole_diameter or <bit diameter>");
  const auto& beam = bha.beam();
  const std::vector<double>& nodes = beam.nodes();
  const std::size_t nn = nodes.size();
  const Index nd = bha_index(2 * nn);
  const Eigen::MatrixXd& K = beam.stiffness_matrix();
  const double g = fe::kGravity, rho_m = bha.loads().mud_density, sin_i = std::sin(bha.loads().inclination);

  // Lateral load toward the low side (negative w): distributed buoyed weight, lumped items.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(nd);
  for (std::size_t e = 0; e + 1 < nn; ++e) {
    const double l = nodes[e + 1] - nodes[e], q = bha.lateral_weight(nodes[e] + 0.5 * l);
    const Index i = bha_index(2 * e);
    f(i) -= q * l / 2;
    f(i + 1) -= q * l * l / 12;
    f(i + 2) -= q * l / 2;
    f(i + 3) += q * l * l / 12;
  }
  if (bha.loads().include_weight) {
    for (const auto& s : lay.sections)
      if (s.connection_mass > 0)
        f(bha_index(2 * bha_node_at(nodes, s.top()))) -= s.connection_mass * g * (1 - rho_m / s.density) * sin_i;
    for (const auto& m : lay.masses)
      f(bha_index(2 * bha_node_at(nodes, m.position))) -= m.mass * g * (1 - rho_m / 7850.0) * sin_i;
  }
  std::vector<bool> held(static_cast<std::size_t>(nd), true);
  for (const Index i : beam.free_dofs()) held[static_cast<std::size_t>(i)] = false;
  const std::vector<double> gap = bha_clearances(bha, nodes);
  std::vector<int> side(nn, 0);  // -1 on the low-side wall, +1 on the high side
  double diag = 0;
  for (Index i = 0; i < nd; ++i) diag = std::max(diag, std::fabs(K(i, i)));
  const double load = std::max(f.cwiseAbs().sum(), 1e-300);
  const double gap_scale = std::max(1e-6, *std::min_element(gap.begin(), gap.end()));

  BhaStatic out;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(nd), R = Eigen::VectorXd::Zero(nd);
  Eigen::VectorXd wy = Eigen::VectorXd::Zero(nd), Ry = Eigen::VectorXd::Zero(nd);
  const int max_iterations = static_cast<int>(4 * nn) + 50;
  if (bha.torque() != 0.0) {
    const BhaTwoPlaneStatic two = bha_static_with_torque(bha, f, held, gap, 4 * max_iterations);
    w = two.x, wy = two.y, R = two.Rx, Ry = two.Ry;
    out.iterations = two.iterations;
    for (std::size_t i = 0; i < nn; ++i)
      if (two.on_wall[i]) side[i] = std::cos(two.angle[i]) < 0 ? -1 : 1;
  } else {
    for (out.iterations = 1;; ++out.iterations) {
      if (out.iterations > max_iterations)
        throw std::runtime_error("component '" + bha.id() + "': the static contact iteration did not settle in " +
                                 std::to_string(max_iterations) + " active-set changes");
      std::vector<Index> unknown;
      w.setZero();
      for (std::size_t i = 0; i < nn; ++i)
        if (side[i] != 0) w(bha_index(2 * i)) = side[i] * gap[i];
      for (Index i = 0; i < nd; ++i)
        if (!held[static_cast<std::size_t>(i)] && !(i % 2 == 0 && side[static_cast<std::size_t>(i / 2)] != 0))
          unknown.push_back(i);
      const Index nu = bha_index(unknown.size());
      if (nu > 0) {
        // K is banded (Hermite elements couple neighbouring nodes only): a sparse LU per active set.
        std::vector<Index> position(static_cast<std::size_t>(nd), -1);
        for (Index a = 0; a < nu; ++a) position[static_cast<std::size_t>(unknown[static_cast<std::size_t>(a)])] = a;
        std::vector<Eigen::Triplet<double>> entries;
        const Eigen::VectorXd rhs_full = f - K * w;
        Eigen::VectorXd rhs(nu);
        for (Index a = 0; a < nu; ++a) {
          const Index i = unknown[static_cast<std::size_t>(a)];
          rhs(a) = rhs_full(i);
          for (Index j = std::max<Index>(0, i - 4); j < std::min<Index>(nd, i + 5); ++j)
            if (const Index b = position[static_cast<std::size_t>(j)]; b >= 0 && K(i, j) != 0.0)
              entries.emplace_back(a, b, K(i, j));
          entries.emplace_back(a, a, 1e-12 * diag);  // holds a rigid mechanism (free top, no contact yet) at rest
        }
        Eigen::SparseMatrix<double> A(nu, nu);
        A.setFromTriplets(entries.begin(), entries.end());
        Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
        lu.compute(A);
        if (lu.info() != Eigen::Success)
          throw std::runtime_error("component '" + bha.id() + "': the static stiffness matrix is singular");
        const Eigen::VectorXd x = lu.solve(rhs);
        for (Index a = 0; a < nu; ++a) w(unknown[static_cast<std::size_t>(a)]) = x(a);
      }
      R = K * w - f;
      bool added = false;
      for (std::size_t i = 0; i < nn; ++i) {
        if (side[i] != 0 || held[2 * i]) continue;
        const double wi = w(bha_index(2 * i));
        if (wi < -gap[i] - 1e-9 * gap_scale) side[i] = -1, added = true;
        else if (wi > gap[i] + 1e-9 * gap_scale) side[i] = 1, added = true;
      }
      if (added) continue;
      // A contact that pulls the BHA onto the wall is released (the worst one at a time).
      std::size_t worst = nn;
      double wrong = 1e-9 * load;
      for (std::size_t i = 0; i < nn; ++i)
        if (side[i] != 0 && side[i] * R(bha_index(2 * i)) > wrong) {
          wrong = side[i] * R(bha_index(2 * i));
          worst = i;
        }
      if (worst == nn) break;
      side[worst] = 0;
    }
  }

  out.nodes = nodes;
  out.clearance = gap;
  std::vector<double> moment, shear;
  bha_internal_forces(bha, nodes, w, moment, shear);
  out.moment = moment;
  out.shear = shear;
  for (std::size_t i = 0; i < nn; ++i) {
    out.deflection.push_back(w(bha_index(2 * i)));
    out.deflection_y.push_back(wy(bha_index(2 * i)));
    out.slope.push_back(w(bha_index(2 * i + 1)));
    out.axial_force.push_back(bha.axial_force(nodes[i]));
  }
  out.bit_tilt = w(1);
  // Side force: the reaction's magnitude (both planes with torque); its side: where it pushes from.
  const auto reaction = [&](const std::string& name, std::size_t node) {
    const double r = R(bha_index(2 * node)), magnitude = std::hypot(r, Ry(bha_index(2 * node)));
    const bool holds = held[2 * node] || side[node] != 0;
    out.reactions.push_back(
        {name, nodes[node], holds ? magnitude : 0.0, holds && r != 0 ? (r > 0 ? "low" : "high") : "", nodes[node]});
  };
  std::vector<bool> named(nn, false);
  reaction("bit", 0);
  named[0] = true;
  for (const auto& st : lay.stabilizers)
    for (const auto& [name, s] : st.contacts()) {
      const std::size_t i = bha_node_at(nodes, s);
      reaction(name, i);
      named[i] = true;
    }
  if (lay.top != fe::EndCondition::Free) {
    reaction("top", nn - 1);
    named[nn - 1] = true;
  }
  int regions = 0;
  for (std::size_t i = 0; i < nn;) {
    if (named[i] || side[i] == 0) {
      ++i;
      continue;
    }
    std::size_t j = i;
    double sum = 0, sum_y = 0;
    for (; j < nn && !named[j] && side[j] == side[i]; ++j) sum += R(bha_index(2 * j)), sum_y += Ry(bha_index(2 * j));
    out.reactions.push_back(
        {"wall" + std::to_string(++regions), nodes[i], std::hypot(sum, sum_y), sum > 0 ? "low" : "high", nodes[j - 1]});
    i = j;
  }
  return out;
}

}  // namespace drillbond::components
