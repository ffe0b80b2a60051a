#include "sim/sliding_mode.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace drillbond::sim_detail {

namespace {
constexpr int kCornerSides[4][2] = {{-1, -1}, {-1, +1}, {+1, -1}, {+1, +1}};  // (side of g1, side of g2)
}  // namespace

bool intersection_weights(const double rate1[4], const double rate2[4], double target1, double target2, double& a1,
                          double& a2) {
  for (int c = 0; c < 4; ++c) {
    // Each field points towards both surfaces: g' has the sign opposite to the side it is on.
    if (!(rate1[c] * kCornerSides[c][0] < 0.0) || !(rate2[c] * kCornerSides[c][1] < 0.0)) return false;
  }
  // The rates are bilinear in (a1, a2): Newton's method from the middle of the square.
  auto rate = [](const double r[4], double u, double v) {
    return (1 - u) * (1 - v) * r[0] + (1 - u) * v * r[1] + u * (1 - v) * r[2] + u * v * r[3];
  };
  a1 = 0.5;
  a2 = 0.5;
  const double scale = std::max({std::fabs(rate1[0]), std::fabs(rate1[3]), std::fabs(rate2[0]), std::fabs(rate2[3])});
  for (int it = 0; it < 50; ++it) {
    const double r1 = rate(rate1, a1, a2) - target1, r2 = rate(rate2, a1, a2) - target2;
    const double j11 = (1 - a2) * (rate1[2] - rate1[0]) + a2 * (rate1[3] - rate1[1]);
    const double j12 = (1 - a1) * (rate1[1] - rate1[0]) + a1 * (rate1[3] - rate1[2]);
    const double j21 = (1 - a2) * (rate2[2] - rate2[0]) + a2 * (rate2[3] - rate2[1]);
    const double j22 = (1 - a1) * (rate2[1] - rate2[0]) + a1 * (rate2[3] - rate2[2]);
    const double det = j11 * j22 - j12 * j21;
    if (!(std::fabs(det) > 0.0)) return false;
    const double d1 = (r1 * j22 - r2 * j12) / det, d2 = (j11 * r2 - j21 * r1) / det;
    a1 -= d1;
    a2 -= d2;
    if (!std::isfinite(a1) || !std::isfinite(a2)) return false;
    if (std::fabs(d1) + std::fabs(d2) < 1e-13 &&
        std::fabs(r1) + std::fabs(r2) <= 1e-9 * scale + std::numeric_limits<double>::min()) {
      // The entry pull (targets) may ask a little beyond the square: its edge then.
      constexpr double kSlack = 1e-6;
      if (a1 < -kSlack || a1 > 1 + kSlack || a2 < -kSlack || a2 > 1 + kSlack) return false;
      a1 = std::clamp(a1, 0.0, 1.0);
      a2 = std::clamp(a2, 0.0, 1.0);
      return true;
    }
  }
  return false;
}

bool SlidingModeSystem::applies(const OdeSystem& inner) {
  for (std::size_t k = 0; k < inner.event_count(); ++k)
    if (inner.event_forceable(k)) return true;
  return false;
}

SlidingModeSystem::SlidingModeSystem(OdeSystem& inner, double t0, double band) : inner_(inner) {
  const std::size_t n = inner.state_size(), m = inner.event_count();
  g_.assign(m, 0.0);
  gp_.assign(m, 0.0);
  fp_.assign(n, 0.0);
  fm_.assign(n, 0.0);
  xp_.assign(n, 0.0);
  observed_.assign(n, 0.0);
  for (int c = 0; c < 4; ++c) {
    corner_f_[c].assign(n, 0.0);
    corner_rates_[c].assign(m, 0.0);
  }
  std::vector<double> x0(n);
  inner.initial_state(x0.data());
  inner.event_functions(t0, x0.data(), g_.data());
  band_.assign(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    if (!inner.event_forceable(k)) continue;
    forceable_.push_back(k);
    band_[k] = band * std::max(1.0, std::isfinite(g_[k]) ? std::fabs(g_[k]) : 1.0);
  }
  // One surface per function: switches whose functions agree to the bit at the start and at three
  // scattered states (a function of the same states written twice) are forced together.
  constexpr int kProbes = 3;
  std::vector<std::vector<double>> probe_g(kProbes + 1, g_);
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  for (int p = 1; p <= kProbes; ++p) {
    for (std::size_t i = 0; i < n; ++i) {
      seed = seed * 6364136223846793005ull + 1442695040888963407ull;
      const double u = static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5;  // in [-0.5, 0.5)
      xp_[i] = x0[i] + u * (1.0 + std::fabs(x0[i]));
    }
    inner.event_functions(t0 + 0.37 * p, xp_.data(), probe_g[p].data());
  }
  auto same_function = [&](std::size_t a, std::size_t b) {
    for (const auto& v : probe_g)
      if (!(v[a] == v[b])) return false;
    return true;
  };
  for (std::size_t k : forceable_) {
    auto it = std::find_if(surfaces_.begin(), surfaces_.end(), [&](const auto& s) { return same_function(s[0], k); });
    if (it == surfaces_.end()) surfaces_.push_back({k});
    else it->push_back(k);
  }
  in_layer_.reserve(surfaces_.size());
}

void SlidingModeSystem::field_and_rates(const std::vector<std::pair<std::size_t, int>>& sides, double t,
                                        const double* x, std::vector<double>& f, std::vector<double>& rates) {
  const std::size_t n = inner_.state_size(), m = inner_.event_count();
  for (const auto& [s, side] : sides)
    for (std::size_t k : surfaces_[s]) inner_.force_event_side(k, side);
  inner_.derivatives(t, x, f.data());
  for (const auto& [s, side] : sides)
    for (std::size_t k : surfaces_[s]) inner_.force_event_side(k, 0);
  // g' by a forward difference along the field (g is smooth in t, x).
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::fabs(f[i]) / (1.0 + std::fabs(x[i])));
  const double dt = std::sqrt(std::numeric_limits<double>::epsilon()) / std::max(1.0, scale);
  for (std::size_t i = 0; i < n; ++i) xp_[i] = x[i] + dt * f[i];
  inner_.event_functions(t + dt, xp_.data(), gp_.data());
  for (std::size_t j = 0; j < m; ++j) rates[j] = (gp_[j] - g_[j]) / dt;
}

bool SlidingModeSystem::slide_on_one(std::size_t s, double t, const double* x, double* xdot) {
  const std::size_t n = inner_.state_size(), k = surfaces_[s][0];
  auto& rates = corner_rates_[0];
  field_and_rates({{s, +1}}, t, x, fp_, rates);
  const double rate_plus = rates[k];
  field_and_rates({{s, -1}}, t, x, fm_, rates);
  const double rate_minus = rates[k];
  if (!(rate_plus < 0.0 && rate_minus > 0.0)) return false;
  // Inside the layer the combination is chosen so that g' = -g / tau: the state is drawn onto the
  // surface (an integrator cannot land exactly on it). tau is 1000 layer-crossing times of the slower
  // side: fast enough to remove the entry offset, slow enough not to make the system stiff.
  const double tau = 1000.0 * band_[k] / std::min(rate_minus, -rate_plus);
  const double a = std::clamp((rate_minus + g_[k] / tau) / (rate_minus - rate_plus), 0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) xdot[i] = a * fp_[i] + (1.0 - a) * fm_[i];
  return true;
}

bool SlidingModeSystem::slide_on_two(std::size_t s1, std::size_t s2, double t, const double* x, double* xdot) {
  const std::size_t n = inner_.state_size(), k1 = surfaces_[s1][0], k2 = surfaces_[s2][0];
  double rate1[4], rate2[4];
  for (int c = 0; c < 4; ++c) {
    field_and_rates({{s1, kCornerSides[c][0]}, {s2, kCornerSides[c][1]}}, t, x, corner_f_[c], corner_rates_[c]);
    rate1[c] = corner_rates_[c][k1];
    rate2[c] = corner_rates_[c][k2];
  }
  // The entry pull of slide_on_one on each surface, from the slowest corner rate towards it.
  auto slowest = [](const double r[4]) {
    return std::min({std::fabs(r[0]), std::fabs(r[1]), std::fabs(r[2]), std::fabs(r[3])});
  };
  const double tau1 = 1000.0 * band_[k1] / slowest(rate1), tau2 = 1000.0 * band_[k2] / slowest(rate2);
  double a1 = 0, a2 = 0;
  if (!intersection_weights(rate1, rate2, -g_[k1] / tau1, -g_[k2] / tau2, a1, a2)) return false;
  const double w[4] = {(1 - a1) * (1 - a2), (1 - a1) * a2, a1 * (1 - a2), a1 * a2};
  for (std::size_t i = 0; i < n; ++i)
    xdot[i] = w[0] * corner_f_[0][i] + w[1] * corner_f_[1][i] + w[2] * corner_f_[2][i] + w[3] * corner_f_[3][i];
  return true;
}

SlidingSwitches SlidingModeSystem::sliding_field(double t, const double* x, double* xdot) {
  inner_.event_functions(t, x, g_.data());
  in_layer_.clear();
  for (std::size_t s = 0; s < surfaces_.size(); ++s)
    if (std::fabs(g_[surfaces_[s][0]]) <= band_[surfaces_[s][0]]) in_layer_.push_back(s);
  if (in_layer_.empty()) return {-1, -1};
  // On two surfaces at once the single-surface field would evaluate the other switch as written, on
  // whichever side of it the state happens to be: the intersection first.
  for (std::size_t i = 0; i < in_layer_.size(); ++i)
    for (std::size_t j = i + 1; j < in_layer_.size(); ++j)
      if (slide_on_two(in_layer_[i], in_layer_[j], t, x, xdot))
        return {static_cast<long>(surfaces_[in_layer_[i]][0]), static_cast<long>(surfaces_[in_layer_[j]][0])};
  for (std::size_t s : in_layer_)
    if (slide_on_one(s, t, x, xdot)) return {static_cast<long>(surfaces_[s][0]), -1};
  return {-1, -1};
}

void SlidingModeSystem::event_functions(double t, const double* x, double* g) {
  inner_.event_functions(t, x, g);
  for (std::size_t k : forceable_)
    if (std::fabs(g[k]) < band_[k]) g[k] = g[k] < 0.0 ? -band_[k] : band_[k];
}

void SlidingModeSystem::derivatives(double t, const double* x, double* xdot) {
  if (sliding_field(t, x, xdot).first < 0) inner_.derivatives(t, x, xdot);
}

SlidingSwitches SlidingModeSystem::sliding_switches(double t, const double* x) {
  return sliding_field(t, x, observed_.data());
}

std::string SlidingModeSystem::surface_name(SlidingSwitches s) const {
  std::string name = inner_.event_name(static_cast<std::size_t>(s.first));
  if (s.second >= 0) name += " and " + inner_.event_name(static_cast<std::size_t>(s.second));
  return name;
}

void SlidingModeSystem::observe(double t, const double* x) {
  const SlidingSwitches s = sliding_switches(t, x);
  if (s == open_) return;
  if (open_.first >= 0) closed_.push_back({surface_name(open_), open_since_, t});
  open_ = s;
  open_since_ = t;
}

std::vector<SlidingInterval> SlidingModeSystem::intervals(double t_end) const {
  auto out = closed_;
  if (open_.first >= 0) out.push_back({surface_name(open_), open_since_, t_end});
  return out;
}

}  // namespace drillbond::sim_detail
