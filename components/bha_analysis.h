#pragma once
// The analyses BHA engineers read off a Bha (docs/components/Bha.md, "Analyses"):
// - mechanical modes: one entry per lateral mode (the two planes are identical, so every mode is
//   an x/y pair of one frequency; a mode here is that pair), shapes and bending moment along the BHA;
// - MAC (modal assurance criterion) to pair the x/y copies of a two-plane solution and to track
//   modes across sweep points by shape;
// - forced response of the linearised beam to mass unbalance (and a lateral bit force harmonic)
//   over an rpm range: deflection, bending moment and support side forces, rpm window;
// - static equilibrium in the inclined hole with the wall as unilateral contacts (active set):
//   deflection, moment, shear, axial force, side forces at the bit, stabilizers and wall regions.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "components/bha.h"

namespace drillbond::components {

// MAC(a, b) = (a^T M b)^2 / ((a^T M a)(b^T M b)): 1 for the same shape, 0 for M-orthogonal ones.
double modal_assurance(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::MatrixXd& M);

// For each shape of `current`, the index of the shape of `previous` it continues (largest MAC, each
// previous shape used once, greedy by MAC). Both lists are vectors of the same dof set.
std::vector<std::size_t> track_modes(const std::vector<Eigen::VectorXd>& previous,
                                     const std::vector<Eigen::VectorXd>& current, const Eigen::MatrixXd& M);

// The same for complex shapes (torque-coupled modes, BhaModeShape::vector), with
// MAC(a, b) = |a^H M b|^2 / ((a^H M a)(b^H M b)); equal to the above for real vectors.
double modal_assurance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, const Eigen::MatrixXd& M);
std::vector<std::size_t> track_modes(const std::vector<Eigen::VectorXcd>& previous,
                                     const std::vector<Eigen::VectorXcd>& current, const Eigen::MatrixXd& M);

// Pairs the modes of a two-plane solution (vectors [x dofs; y dofs], `M` one plane's mass matrix)
// into mechanical modes: two modes are the x/y copies of one when their frequencies agree to
// `tolerance` (relative) and the dominant-plane shapes have MAC > 0.99. Returns the pairs
// (i, j) with i < j (j == i for a mode left unpaired), ordered by i.
std::vector<std::pair<std::size_t, std::size_t>> pair_planes(const std::vector<double>& frequencies,
                                                             const std::vector<Eigen::VectorXd>& vectors,
                                                             const Eigen::MatrixXd& M, double tolerance = 1e-6);

struct BhaModeShape {
  double frequency_hz = 0;
  double participation = 0;
  std::vector<double> deflection;  // at BhaProfileGrid nodes, max |w| = 1
  std::vector<double> moment;      // EI w'' for that scaling [N m per m of deflection]
  // The full nodal vector (w, theta per node) in the whirl coordinate z = x + i y: the real shape of
  // one plane without torque, the twisted shape with it; for tracking modes by shape (MAC).
  Eigen::VectorXcd vector;
};
// The first `count` mechanical modes of the Bha's FE model, on its nodes (Bha::beam().nodes()).
std::vector<BhaModeShape> bha_mode_shapes(const Bha& bha, std::size_t count);

struct BhaForcedResponse {
  std::vector<double> rpm;
  std::vector<double> nodes;                    // s [m]
  std::vector<std::vector<double>> deflection;  // [rpm][node] whirl radius |w| [m]
  std::vector<std::vector<double>> moment;      // [rpm][node] |EI w''| [N m]
  std::vector<std::vector<double>> stress;      // [rpm][node] bending stress |M| (OD/2) / I [Pa]
  std::vector<std::string> supports;            // bit (if pinned/fixed) and pinned stabilizers
  std::vector<double> support_position;
  std::vector<std::vector<double>> side_force;  // [rpm][support] |reaction| [N]
  std::vector<double> clearance;                // per node: wall (or contact stabilizer) clearance [m]
};
// Steady response of one plane (the other is the same a quarter period later: circular whirl) to
// every item's unbalance m e Omega^2 (all in phase, the worst case) at the rotary speed and to the
// Bha's bit_force at bit_force_order x the rotary speed, amplitudes added (a bound on the peak).
// Damping: structural, K (1 + 2 i zeta) with zeta = damping_ratio (zeta at every resonance).
BhaForcedResponse bha_forced_response(const Bha& bha, double rpm_from, double rpm_to, std::size_t count);

struct RpmBand {
  double from = 0, to = 0;
  bool safe = true;
  std::string reason;  // why not safe: "deflection reaches the clearance at ... m", ...
};
// Bands of rpm where the response stays inside the clearance and below the limits (0 = no limit).
std::vector<RpmBand> rpm_window(const BhaForcedResponse& r, double side_force_limit, double stress_limit);

struct BhaReaction {
  std::string name;       // "bit", a stabilizer's name, "wall<k>" for a wall-contact region
  double position = 0;    // [m from the bit]; a wall region's lowest contact node (tangency)
  double side_force = 0;  // magnitude [N]
  std::string wall;       // "low" or "high": the side the support pushes the BHA from ("" for none)
  double to = 0;          // wall region: highest contact node [m]
};
struct BhaStatic {
  std::vector<double> nodes, deflection, slope, moment, shear, axial_force, clearance;  // along the BHA, SI
  // Out of the plane of the inclination, a quarter turn from the high side in the sense of rotation
  // (x toward y): nonzero only with the drive torque, which twists the deflection out of that plane.
  std::vector<double> deflection_y;
  std::vector<BhaReaction> reactions;
  double bit_tilt = 0;  // slope at the bit [rad], positive toward the high side
  int iterations = 0;
};
// Static equilibrium in the plane of the inclination (w positive toward the high side): K w = f + R
// with K the FE stiffness under the axial force (elastic + geometric), f the lateral buoyed weight
// (distributed and lumped), R the support and wall reactions; every node not held by a support is
// a unilateral contact |w| <= clearance (active-set iteration). With the Bha's torque both planes:
// [[K, A], [-A, K]] [x; y] = [f; 0] + R, contacts |(x, y)| <= clearance with radial reactions; side
// forces are the reactions' magnitudes; slope, moment and shear stay those of the inclination's plane. Throws
// std::runtime_error if the hole diameter is unknown or the iteration does not settle.
BhaStatic bha_static(const Bha& bha);

}  // namespace drillbond::components
