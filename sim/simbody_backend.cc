// Simbody (SimTKmath) backend: the OdeSystem becomes a SimTK::System with one Subsystem whose
// continuous states are all z variables. zdot and the event witnesses are computed when the state is
// realized to Stage::Acceleration. Events are Simbody event triggers (both sign directions), which
// the integrator localises; we then restart the integrator at the post-event state.
#include <algorithm>
#include <cmath>
#include <limits>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "SimTKcommon.h"
#include "simmath/CPodesIntegrator.h"
#include "simmath/ExplicitEulerIntegrator.h"
#include "simmath/Integrator.h"
#include "simmath/RungeKutta2Integrator.h"
#include "simmath/RungeKutta3Integrator.h"
#include "simmath/RungeKuttaFeldbergIntegrator.h"
#include "simmath/RungeKuttaMersonIntegrator.h"
#include "simmath/SemiExplicitEuler2Integrator.h"
#include "simmath/VerletIntegrator.h"
#include "sim/detail/run_context.h"

namespace drillbond::sim_detail {
namespace {

// Localisation window requested from Simbody, in units of the system time scale; Simbody further
// multiplies it by the accuracy setting. Default is 0.1; we ask for a tighter window.
constexpr double kEventWindow = 1e-3;

class OdeSubsystemGuts : public SimTK::Subsystem::Guts {
 public:
  explicit OdeSubsystemGuts(RunContext* ctx) : SimTK::Subsystem::Guts("drillbond::OdeSystem", "1.0"), ctx_(ctx) {}

  SimTK::Subsystem::Guts* cloneImpl() const override { return new OdeSubsystemGuts(*this); }

  int realizeSubsystemTopologyImpl(SimTK::State& s) const override {
    SimTK::Vector z0(static_cast<int>(ctx_->n));
    if (ctx_->n) ctx_->sys.initial_state(&z0[0]);
    allocateZ(s, z0);
    event_ids_.clear();
    if (ctx_->m) {
      allocateEventTriggersByStage(s, SimTK::Stage::Acceleration, static_cast<int>(ctx_->m));
      const auto& def = getSystem().getDefaultSubsystem();
      for (std::size_t k = 0; k < ctx_->m; ++k) event_ids_.push_back(def.createEventId(getMySubsystemIndex(), s));
    }
    return 0;
  }

  int realizeSubsystemAccelerationImpl(const SimTK::State& s) const override {
    const SimTK::Vector& z = getZ(s);
    SimTK::Vector& zdot = updZDot(s);
    const double t = s.getTime();
    const double* zp = z.size() ? &z[0] : nullptr;
    double* zdp = zdot.size() ? &zdot[0] : nullptr;
    ctx_->rhs(t, zp, zdp);
    // A NaN/Inf derivative is reported to Simbody as a failed realization (it then reduces the step
    // and, if that does not help, gives up with an exception). Passing NaN on to CPodes instead can
    // make it loop forever at a fixed time.
    for (std::size_t i = 0; i < ctx_->n; ++i)
      if (!std::isfinite(zdp[i])) throw std::runtime_error("non-finite derivative of " + ctx_->sys.state_name(i));
    if (ctx_->m) {
      SimTK::Vector& g = updEventTriggersByStage(s, SimTK::Stage::Acceleration);
      ctx_->sys.event_functions(t, zp, &g[0]);
    }
    return 0;
  }

  void calcEventTriggerInfoImpl(const SimTK::State&, SimTK::Array_<SimTK::EventTriggerInfo>& info) const override {
    info.clear();
    for (std::size_t k = 0; k < ctx_->m; ++k) {
      SimTK::EventTriggerInfo e(event_ids_[k]);
      e.setTriggerOnRisingSignTransition(true);
      e.setTriggerOnFallingSignTransition(true);
      e.setRequiredLocalizationTimeWindow(kEventWindow);
      info.push_back(e);
    }
  }

 private:
  RunContext* ctx_;
  mutable SimTK::Array_<SimTK::EventId> event_ids_;
};

class OdeSubsystem : public SimTK::Subsystem {
 public:
  OdeSubsystem(SimTK::System& sys, RunContext* ctx) {
    adoptSubsystemGuts(new OdeSubsystemGuts(ctx));
    sys.adoptSubsystem(*this);
  }
};

class OdeSystemGuts : public SimTK::System::Guts {
 public:
  OdeSystemGuts() : SimTK::System::Guts("drillbond::OdeSystem", "1.0") {}
  SimTK::System::Guts* cloneImpl() const override { return new OdeSystemGuts(*this); }

  // There are no q or u variables (nq = nu = 0), so the kinematic matrix N is empty. Integrators
  // that treat q and u specially (semi-explicit Euler, Verlet) call these.
  void multiplyByNImpl(const SimTK::State&, const SimTK::Vector&, SimTK::Vector& dq) const override { dq.resize(0); }
  void multiplyByNTransposeImpl(const SimTK::State&, const SimTK::Vector&, SimTK::Vector& fu) const override {
    fu.resize(0);
  }
  void multiplyByNPInvImpl(const SimTK::State&, const SimTK::Vector&, SimTK::Vector& u) const override { u.resize(0); }
  void multiplyByNPInvTransposeImpl(const SimTK::State&, const SimTK::Vector&, SimTK::Vector& fq) const override {
    fq.resize(0);
  }
};

class SimbodyOdeSystem : public SimTK::System {
 public:
  explicit SimbodyOdeSystem(RunContext* ctx) {
    adoptSystemGuts(new OdeSystemGuts());
    SimTK::DefaultSystemSubsystem defsub(*this);
    OdeSubsystem sub(*this, ctx);
  }
};

std::unique_ptr<SimTK::Integrator> make_integrator(const std::string& name, const SimTK::System& sys) {
  using namespace SimTK;
  if (name == "rk-merson") return std::make_unique<RungeKuttaMersonIntegrator>(sys);
  if (name == "rk-feldberg") return std::make_unique<RungeKuttaFeldbergIntegrator>(sys);
  if (name == "rk3") return std::make_unique<RungeKutta3Integrator>(sys);
  if (name == "rk2") return std::make_unique<RungeKutta2Integrator>(sys);
  if (name == "explicit-euler") return std::make_unique<ExplicitEulerIntegrator>(sys);
  if (name == "semi-explicit-euler2") return std::make_unique<SemiExplicitEuler2Integrator>(sys);
  if (name == "verlet") return std::make_unique<VerletIntegrator>(sys);
  if (name == "cpodes-bdf") return std::make_unique<CPodesIntegrator>(sys, CPodes::BDF, CPodes::Newton);
  if (name == "cpodes-adams") return std::make_unique<CPodesIntegrator>(sys, CPodes::Adams, CPodes::Functional);
  throw std::invalid_argument("simbody backend: unknown method " + name);
}

const double* zdata(const SimTK::State& s) { return s.getNZ() ? &s.getZ()[0] : nullptr; }

}  // namespace

void run_simbody(RunContext& ctx) {
  SimbodyOdeSystem sys(&ctx);
  SimTK::State state = sys.realizeTopology();
  sys.realizeModel(state);
  state.setTime(ctx.set.t_start);
  if (ctx.n && !state.getZ().hasContiguousData())
    throw std::logic_error("simbody backend: z variables are not contiguous");

  std::unique_ptr<SimTK::Integrator> integ = make_integrator(ctx.set.method, sys);
  integ->setAccuracy(ctx.set.accuracy);
  if (ctx.set.max_step > 0) integ->setMaximumStepSize(ctx.set.max_step);
  if (ctx.set.initial_step > 0) integ->setInitialStepSize(ctx.set.initial_step);
  // A step-size floor turns "cannot make progress" into an exception (CPodes otherwise keeps taking
  // steps with t + h == t, e.g. at a time where the derivative is infinite).
  const double t_scale = std::max({1.0, std::fabs(ctx.set.t_start), std::fabs(ctx.set.t_end)});
  integ->setMinimumStepSize(std::min(64 * std::numeric_limits<double>::epsilon() * t_scale,
                                     ctx.set.initial_step > 0 ? ctx.set.initial_step : 1.0));
  integ->setAllowInterpolation(true);
  integ->setReturnEveryInternalStep(true);  // lets us check the state and the interrupt flag every step

  double t_checked = ctx.set.t_start;
  try {
    integ->initialize(state);
    if (!ctx.after_step(ctx.set.t_start, zdata(integ->getState()))) return;
    if (!ctx.emit(zdata(integ->getState()))) return;
    while (!ctx.outputs_done()) {
      const SimTK::Integrator::SuccessfulStepStatus status = integ->stepTo(ctx.next_output_time());
      const SimTK::State& adv = integ->getAdvancedState();
      if (adv.getTime() != t_checked) {
        t_checked = adv.getTime();
        if (!ctx.after_step(t_checked, zdata(adv))) break;
      }
      switch (status) {
        case SimTK::Integrator::ReachedReportTime:
          if (!ctx.emit(zdata(integ->getState()))) return;
          break;
        case SimTK::Integrator::ReachedEventTrigger:
          ctx.stats.events += static_cast<long>(integ->getTriggeredEvents().size());
          // Nothing in the state changes, but the derivative has a kink: restart the method there.
          integ->reinitialize(SimTK::Stage::Dynamics, false);
          break;
        case SimTK::Integrator::EndOfSimulation:
          ctx.fail(adv.getTime(), "integrator ended the simulation early");
          break;
        default:
          break;
      }
      if (ctx.stopped()) break;
    }
  } catch (const std::exception& e) {
    ctx.fail(integ->getAdvancedState().getTime(), e.what());
  }
  ctx.stats.steps = integ->getNumStepsTaken();
  ctx.stats.failed_steps = integ->getNumErrorTestFailures() + integ->getNumConvergenceTestFailures() +
                           integ->getNumRealizationFailures();
}

}  // namespace drillbond::sim_detail
