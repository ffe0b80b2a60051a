#pragma once
// Sliding-mode (Filippov) integration of a system with discontinuous switches. Where a forceable
// switching function g_k is (numerically) zero and the vector fields on both sides point into the
// surface (dg/dt > 0 on the g < 0 side, < 0 on the g > 0 side), the state slides along g_k = 0 with
// Filippov's convex combination f = a f+ + (1 - a) f-, a = g'- / (g'- - g'+), which keeps dg/dt = 0:
// no chattering, large steps. Where two such surfaces meet and the four fields around their
// intersection all point into it, the state slides on the intersection with the bilinear
// combination of Dieci & Lopez (2011) of the four fields. Elsewhere the system is integrated as it
// is. Switches with the same function (sign(y) written in two expressions) are one surface, forced
// together. See docs/integrators.md.
#include <string>
#include <utility>
#include <vector>

#include "numerics/ode_system.h"
#include "sim/integrator.h"

namespace drillbond::sim_detail {

// The surfaces a state slides on (as the first switch of each): `first` alone (second = -1), both, or
// none (first = -1).
using SlidingSwitches = std::pair<long, long>;

// Weights (a1, a2) in [0, 1]^2 of the bilinear combination of four fields around the intersection of
// g1 = 0 and g2 = 0, f = (1-a1)(1-a2) f-- + (1-a1) a2 f-+ + a1 (1-a2) f+- + a1 a2 f++ (first sign: the
// side of g1), that gives the rates g1' = target1, g2' = target2. rate1[c], rate2[c] are g1', g2' along
// corner c's field, corners in the order --, -+, +-, ++. Requires the attractivity conditions of
// Dieci & Lopez (2011): g1' > 0 at both corners with g1 < 0 and < 0 at both with g1 > 0, the same for
// g2 (then the weights for zero targets are unique in the open square). False when they fail or
// Newton's method does not converge inside the square.
bool intersection_weights(const double rate1[4], const double rate2[4], double target1, double target2, double& a1,
                          double& a2);

class SlidingModeSystem final : public OdeSystem {
 public:
  // `band`: |g_k| below band * max(1, |g_k(t0, x0)|) is the sliding layer around the surface; it must
  // be wider than the integrator's error tolerance (a step across the discontinuity is rejected, so
  // the state otherwise hovers a few tolerances short of the surface).
  SlidingModeSystem(OdeSystem& inner, double t0, double band);

  // True when the inner system has a forceable switch (otherwise the wrapper is not needed).
  static bool applies(const OdeSystem& inner);

  std::size_t state_size() const override { return inner_.state_size(); }
  void initial_state(double* x) const override { inner_.initial_state(x); }
  void derivatives(double t, const double* x, double* xdot) override;
  std::size_t event_count() const override { return inner_.event_count(); }
  // Inside a switch's layer its function reads +-band (its sign kept): a state resting on the surface
  // is not a root at every step (CVODE refuses roots at and very near the restart time).
  void event_functions(double t, const double* x, double* g) override;
  bool analytic_jacobian(double t, const double* x, double* J) override { return inner_.analytic_jacobian(t, x, J); }
  std::string state_name(std::size_t i) const override { return inner_.state_name(i); }
  bool is_quadrature_state(std::size_t i) const override { return inner_.is_quadrature_state(i); }
  std::string event_name(std::size_t k) const override { return inner_.event_name(k); }
  bool keeps_history() const override { return inner_.keeps_history(); }
  void accepted_step(double t, const double* x, const double* xdot) override { inner_.accepted_step(t, x, xdot); }
  double max_step_limit() const override { return inner_.max_step_limit(); }

  // The switches the state slides on at (t, x). Records sliding intervals for the run report when
  // called at output times through observe().
  SlidingSwitches sliding_switches(double t, const double* x);
  void observe(double t, const double* x);
  std::vector<SlidingInterval> intervals(double t_end) const;

 private:
  // Fills xdot with the sliding field if (t, x) slides on one or two switches and returns them.
  SlidingSwitches sliding_field(double t, const double* x, double* xdot);
  // On surface s (an index into surfaces_), or on the intersection of surfaces s1 and s2.
  bool slide_on_one(std::size_t s, double t, const double* x, double* xdot);
  bool slide_on_two(std::size_t s1, std::size_t s2, double t, const double* x, double* xdot);
  // g' (of every switch, into rates) along the field with the given surfaces forced to the given
  // sides (the others as written).
  void field_and_rates(const std::vector<std::pair<std::size_t, int>>& sides, double t, const double* x,
                       std::vector<double>& f, std::vector<double>& rates);
  std::string surface_name(SlidingSwitches s) const;

  OdeSystem& inner_;
  std::vector<std::size_t> forceable_, in_layer_;
  std::vector<std::vector<std::size_t>> surfaces_;  // forceable switches grouped by equal functions
  std::vector<double> band_, g_, gp_, fp_, fm_, xp_, observed_;
  std::vector<double> corner_f_[4], corner_rates_[4];
  std::vector<SlidingInterval> closed_;
  SlidingSwitches open_{-1, -1};
  double open_since_ = 0;
};

}  // namespace drillbond::sim_detail
