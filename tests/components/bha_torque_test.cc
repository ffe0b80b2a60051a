// The drive torque in the analyses of `drillbond bha` (components/bha_analysis.h):
// - the torque-coupled modes by shift-invert against the dense complex eigen-solve of the same FE
//   matrices written here, (K - i A) Z = w^2 M Z over the free dofs (L^-1 (K - i A) L^-H, M = L L^H);
// - the static solve with torque against the closed-form deflection of a pinned-pinned beam-column
//   under torque T, compression P and a uniform lateral load q: in the whirl coordinate z = x + i y
//   EI z'''' - i T z''' + P z'' = -q (Greenhill 1883; Timoshenko & Gere, "Theory of Elastic Stability",
//   sec. 2.9, for the torque term), z = a + b s + c e^{i k1 s} + d e^{i k2 s} - q s^2 / (2 P) with
//   k1,2 = (T +- sqrt(T^2 + 4 EI P)) / (2 EI), z = z'' = 0 at both ends; the bit's side force is
//   |EI z'''(0) + P z'(0)| (the transverse force at the pin).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>

#include "components/bha.h"
#include "components/bha_analysis.h"
#include "xml/component_children.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.80665;

std::unique_ptr<components::Component> torque_bha(const std::string& attributes, const std::string& children) {
  const std::string text = "<model name=\"t\">\n<component id=\"bha\" type=\"Bha\" " + attributes + ">\n" + children +
                           "</component>\n</model>\n";
  return xml::build_component(xml::parse_string(text), "bha");
}
const components::Bha& torque_bha_of(const std::unique_ptr<components::Component>& c) {
  return dynamic_cast<const components::Bha&>(*c);
}

// w^2 of the dense complex problem, ascending real part: Eigen's dense solve, then each of the lowest
// `count` refined by inverse iteration about it with a dense LU (the dense solve alone is accurate to
// rounding times the largest w^2, 1e12 here, i.e. about 1e-5 of the lowest).
std::vector<Complex> dense_torque_omega_squared(const components::Bha& bha, std::size_t count) {
  const auto& beam = bha.beam();
  const auto& free = beam.free_dofs();
  const auto nf = static_cast<Eigen::Index>(free.size());
  const Eigen::MatrixXd A = beam.torque_matrix(bha.torque());
  Eigen::MatrixXcd Kz(nf, nf), Mz(nf, nf);
  Eigen::MatrixXd M(nf, nf);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j) {
      const auto a = free[static_cast<std::size_t>(i)], b = free[static_cast<std::size_t>(j)];
      Kz(i, j) = Complex(beam.stiffness_matrix()(a, b), -A(a, b));
      M(i, j) = beam.mass_matrix()(a, b);
    }
  Mz = M.cast<Complex>();
  const Eigen::MatrixXd Linv = Eigen::LLT<Eigen::MatrixXd>(M).matrixL().solve(Eigen::MatrixXd::Identity(nf, nf));
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(Linv.cast<Complex>() * Kz * Linv.transpose().cast<Complex>(),
                                                       false);
  std::vector<Complex> w2(es.eigenvalues().data(), es.eigenvalues().data() + nf);
  std::sort(w2.begin(), w2.end(), [](Complex a, Complex b) { return a.real() < b.real(); });
  w2.resize(count);
  for (Complex& mu : w2) {
    // x <- (K - i A - mu M)^-1 M x converges to the eigenvector of the eigenvalue nearest mu, and the
    // growth per step to 1 / (w^2 - mu).
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Kz - mu * Mz);
    Eigen::VectorXcd x = Eigen::VectorXcd::Ones(nf), next;
    Complex growth = 0;
    for (int step = 0; step < 4; ++step) {
      next = lu.solve(Mz * x);
      const Eigen::Index at = [&] {
        Eigen::Index k = 0;
        next.cwiseAbs().maxCoeff(&k);
        return k;
      }();
      growth = next(at) / x(at);
      x = next / next(at);
    }
    mu += 1.0 / growth;
  }
  return w2;
}

// A layout with every kind of item (sections of two sizes, a pinned and a contact stabilizer, a lumped
// item), at a collar torque and at 0.9 of the Greenhill torque of its slender 4 in top span.
TEST(BhaTorque, ShiftInvertModesMatchTheDenseComplexSolve) {
  const std::string children = R"(<bit condition="pinned"/>
<section length="3 ft" outer_diameter="8 in" inner_diameter="2-13/16 in"/>
<stabilizer name="near_bit"/>
<section length="30 ft" outer_diameter="8 in" inner_diameter="2-13/16 in" connection_mass="60 kg"/>
<mass name="mwd" mass="250 kg" inertia="40 kg*m^2"/>
<section length="30 ft" outer_diameter="6-1/2 in" inner_diameter="2-13/16 in"/>
<stabilizer name="contact" blade_diameter="12 in" pinned="false"/>
<section length="60 ft" outer_diameter="4 in" inner_diameter="2 in"/>
<top condition="pinned"/>
)";
  // EI of the 4 in pipe and its span's Greenhill torque 2 pi EI / L (P = 0 there: no WOB).
  const double EI = 210e9 * kPi / 64 * (std::pow(0.1016, 4) - std::pow(0.0508, 4)), Lspan = 60 * 0.3048;
  for (const double T : {30e3, 0.9 * 2 * kPi * EI / Lspan}) {
    char attributes[256];
    std::snprintf(attributes, sizeof attributes,
                  "modes=\"6\" element_length=\"0.25\" include_weight=\"0\" hole_diameter=\"12-1/4 in\" "
                  "torque=\"%.17g\"",
                  T);
    const auto c = torque_bha(attributes, children);
    const auto& bha = torque_bha_of(c);
    const auto shapes = components::bha_mode_shapes(bha, 6);
    const auto dense = dense_torque_omega_squared(bha, 6);
    ASSERT_EQ(shapes.size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
      const double w2 = dense[k].real(), f = std::copysign(std::sqrt(std::fabs(w2)), w2) / (2 * kPi);
      std::printf("T = %.4g N m, mode %zu: shift-invert %.12g Hz, dense %.12g Hz\n", T, k + 1, shapes[k].frequency_hz,
                  f);
      // f^2 is w^2 / (2 pi)^2: 1e-8 on w^2 is 5e-9 on f.
      EXPECT_NEAR(shapes[k].frequency_hz, f, 5e-9 * std::fabs(f)) << "T = " << T << ", mode " << k + 1;
    }
  }
}

// Closed-form deflection and bit force of the pinned-pinned beam-column under torque (header).
struct TorqueBeamColumn {
  double EI, P, T, q, L;
  Eigen::Vector4cd coefficients() const {
    const double root = std::sqrt(T * T + 4 * EI * P);
    const Complex i1(0, (T + root) / (2 * EI)), i2(0, (T - root) / (2 * EI));
    // Rows: z(0), z''(0), z(L), z''(L); unknowns a, b, c, d.
    Eigen::Matrix4cd S;
    Eigen::Vector4cd rhs;
    S << 1, 0, 1, 1, 0, 0, i1 * i1, i2 * i2, 1, L, std::exp(i1 * L), std::exp(i2 * L), 0, 0, i1 * i1 * std::exp(i1 * L),
        i2 * i2 * std::exp(i2 * L);
    rhs << 0, q / P, q * L * L / (2 * P), q / P;
    return S.fullPivLu().solve(rhs);
  }
  Complex z(double s, int derivative) const {
    const Eigen::Vector4cd a = coefficients();
    const double root = std::sqrt(T * T + 4 * EI * P);
    const Complex i1(0, (T + root) / (2 * EI)), i2(0, (T - root) / (2 * EI));
    const auto power = [](Complex x, int n) { return n == 0 ? Complex(1) : std::pow(x, n); };
    Complex v = a(2) * power(i1, derivative) * std::exp(i1 * s) + a(3) * power(i2, derivative) * std::exp(i2 * s);
    if (derivative == 0) v += a(0) + a(1) * s - q * s * s / (2 * P);
    if (derivative == 1) v += a(1) - q * s / P;
    if (derivative == 2) v += -q / P;
    return v;
  }
  double bit_force() const { return std::abs(EI * z(0, 3) + P * z(0, 1)); }
};

TEST(BhaTorque, StaticDeflectionAndBitForceMatchTheBeamColumnUnderTorque) {
  const double Do = 0.2032, Di = 0.0714, L = 10, rho = 7850;
  const double EI = 210e9 * kPi / 64 * (std::pow(Do, 4) - std::pow(Di, 4)), Pe = kPi * kPi * EI / (L * L);
  const double q = rho * kPi / 4 * (Do * Do - Di * Di) * kG;  // horizontal hole, no mud
  for (const double P : {0.2 * Pe, 0.5 * Pe}) {
    const double T = 0.5 * 2 * std::sqrt(EI * (Pe - P));  // half Greenhill's torque at this WOB
    const TorqueBeamColumn exact{EI, P, T, q, L}, planar{EI, P, 1e-9, q, L};
    char attributes[512];
    std::snprintf(attributes, sizeof attributes,
                  "modes=\"2\" element_length=\"0.25\" inclination=\"90\" hole_diameter=\"1\" wob=\"%.17g\" "
                  "torque=\"%.17g\"",
                  P, T);
    const auto c = torque_bha(attributes,
                              "<section length=\"10\" outer_diameter=\"0.2032\" inner_diameter=\"0.0714\" "
                              "density=\"7850\"/>\n");
    const auto s = components::bha_static(torque_bha_of(c));
    double worst = 0, largest = 0;
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      const Complex z = exact.z(s.nodes[i], 0);
      worst = std::max(worst, std::abs(Complex(s.deflection[i], s.deflection_y[i]) - z));
      largest = std::max(largest, std::abs(z));
    }
    // y is antisymmetric about mid-span (the load is symmetric): its largest value against x's.
    double x_max = 0, y_max = 0;
    for (double at = 0; at <= L; at += 0.05) {
      x_max = std::max(x_max, std::fabs(exact.z(at, 0).real()));
      y_max = std::max(y_max, std::fabs(exact.z(at, 0).imag()));
    }
    double bit = 0;
    for (const auto& r : s.reactions)
      if (r.name == "bit") bit = r.side_force;
    std::printf(
        "P = %.2f Pe, T = %.4g N m: largest |x|, |y| closed form %.5g, %.5g m, largest FE error %.2e m; bit "
        "%.2f N (closed form %.2f, without torque %.2f)\n",
        P / Pe, T, x_max, y_max, worst, bit, exact.bit_force(), planar.bit_force());
    // The torque turns the deflection out of the plane by a measurable angle, and changes the bit force.
    ASSERT_GT(y_max, 0.02 * x_max);
    ASSERT_GT(std::fabs(exact.bit_force() - planar.bit_force()), 1e-3 * planar.bit_force());
    EXPECT_LT(worst, 1e-5 * largest);
    EXPECT_NEAR(bit, exact.bit_force(), 1e-4 * exact.bit_force());
  }
}

}  // namespace
}  // namespace drillbond
