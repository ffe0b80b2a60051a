#pragma once
// Constitutive laws: the maps an element applies to its input variables. A law maps n_in inputs to
// n_out outputs (a one-port C: q -> e; a source: nothing -> value; a C-field: q[n] -> e[n]).
// Laws are evaluated on the hot path: evaluate() must not allocate.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace drillbond {

class StateHistory;  // numerics/state_history.h

// What a law may read besides its inputs: time, the full state vector and, in a run of a model with
// delay laws, the accepted past of the states (null outside a run: static solves, linearisation).
struct LawContext {
  double t = 0.0;
  const double* x = nullptr;
  const StateHistory* history = nullptr;
};

// Lets a law that names states ("C1.state") find their index in x when the model is compiled.
class StateResolver {
 public:
  virtual ~StateResolver() = default;
  // Index of the named state, or nullopt. Names: "ID.state" (one-port storage), "ID.state1".. (fields).
  virtual std::optional<std::size_t> find_state(const std::string& name) const = 0;
  virtual std::vector<std::string> state_names() const = 0;
};

class Law {
 public:
  Law(std::size_t n_in, std::size_t n_out) : n_in_(n_in), n_out_(n_out) {}
  virtual ~Law() = default;

  std::size_t inputs() const { return n_in_; }
  std::size_t outputs() const { return n_out_; }

  virtual void evaluate(const double* in, double* out, const LawContext& ctx) const = 0;

  // The law bound to a compiled model's states: a copy with the state indices resolved, which the
  // compiled program owns, or nullptr when the law reads no states (the program shares this one).
  // Never changes this law, so one graph compiles into any number of programs. Throws
  // std::invalid_argument naming what it cannot resolve.
  virtual std::shared_ptr<Law> bind(const StateResolver& /*states*/) const { return nullptr; }

  // A law whose evaluate() writes evaluation state (muParser's bound variables) returns a fresh,
  // already bound copy for each run (RunData), so that runs on different threads never share it.
  // Stateless laws (the default: nullptr) are shared by every run as they are.
  virtual std::shared_ptr<Law> make_run_copy() const { return nullptr; }

  // out = gain * in for a one-input one-output law that is linear with a constant gain.
  virtual std::optional<double> linear_gain() const { return std::nullopt; }
  virtual bool depends_on_time() const { return false; }
  virtual bool depends_on_state() const { return false; }
  // The value a time-dependent source law stands for in a static solve: its mean over one period (a
  // harmonic force its constant part, a pulse train its mean, a moving rock profile's rate 0), so that
  // an equilibrium exists about which the source oscillates. nullopt (the default, and any user
  // expression of t): no declared mean, the static solve evaluates the law at its time t.
  // docs/static-equilibrium.md, "Time-dependent sources".
  virtual std::optional<double> time_average() const { return std::nullopt; }
  // Delay laws (x(t - tau)): the longest delay the law reads (> 0 makes each run keep a state
  // history that long, numerics/state_history.h) and its shortest constant delay (> 0 caps the
  // integrators' step there; 0 for a delay that varies, which is then extrapolated in a longer step).
  virtual double history_span() const { return 0; }
  virtual double min_delay() const { return 0; }

  // Energy stored by a storage law at the given inputs (displacements or momenta), with zero at
  // zero input: the line integral of out . d(in) along the straight path from 0 (a conservative
  // field gives the same value along any path). The default integrates numerically; laws with a
  // closed form override it.
  virtual double stored_energy(const double* in, const LawContext& ctx) const;

  // Switching functions whose sign changes the integrator localises (contact onset/release).
  virtual std::size_t event_count() const { return 0; }
  virtual void event_functions(const double* /*in*/, double* /*g*/, const LawContext& /*ctx*/) const {}
  // A discontinuous switch k (a relation, sign, step) can be held on one side: side +1 evaluates the law
  // as if g_k > 0, -1 as if g_k < 0, 0 as written. Sliding-mode integration (sim/sliding_mode.h) uses it
  // to evaluate the vector field on both sides of a switching surface. The side is evaluation state: a
  // law with forceable switches must make run copies (make_run_copy), and only a run's copy is forced.
  virtual bool event_forceable(std::size_t /*k*/) const { return false; }
  virtual void force_event_side(std::size_t /*k*/, int /*side*/) const {}
  // The switch as the user wrote it ("x >= 1"), for run reports.
  virtual std::string event_description(std::size_t /*k*/) const { return {}; }

  // A formula a reader can check, with the given input names ("q_C1 / 0.5").
  virtual std::string describe(const std::vector<std::string>& input_names) const = 0;

 private:
  std::size_t n_in_, n_out_;
};

using LawPtr = std::shared_ptr<Law>;

// A constant law at `law`'s time average, for a static solve; nullptr when the law does not depend on
// time or declares no average (Law::time_average).
LawPtr time_average_law(const Law& law);

// out = gain * in. `display` is how to print it: "x/C" reads better than "2*x" for a compliance.
class LinearLaw final : public Law {
 public:
  explicit LinearLaw(double gain, bool print_as_division = false);
  void evaluate(const double* in, double* out, const LawContext&) const override { out[0] = gain_ * in[0]; }
  std::optional<double> linear_gain() const override { return gain_; }
  double stored_energy(const double* in, const LawContext&) const override { return 0.5 * gain_ * in[0] * in[0]; }
  std::string describe(const std::vector<std::string>& input_names) const override;

 private:
  double gain_;
  bool divide_;
};

// A source value or ratio that is a constant.
class ConstantLaw final : public Law {
 public:
  explicit ConstantLaw(double value) : Law(0, 1), value_(value) {}
  void evaluate(const double*, double* out, const LawContext&) const override { out[0] = value_; }
  double value() const { return value_; }
  std::string describe(const std::vector<std::string>&) const override;

 private:
  double value_;
};

// A law written by the user as a muParser expression of its inputs, of time `t`, of named states
// ("C1.state") and of model parameters (bound as constants). Functions beyond muParser's own:
// sign(x), pos(x) = max(x, 0), step(x) = x > 0 ? 1 : 0, clamp(x, lo, hi), and delay(S, tau): state S
// at t - tau (tau >= 0 a constant expression of parameters), read from the run's state history (the
// initial value before the start; the current value outside a run).
// evaluate() writes the parser's variables: one law object serves one thread; a compiled program
// gives each run its own copy (make_run_copy).
class ExpressionLaw final : public Law {
 public:
  // `input_names`: the names the expression uses for its inputs ("q", "p", "f", "e"; empty for a
  // source). Throws std::invalid_argument with muParser's message on a syntax error.
  ExpressionLaw(std::string expression, std::vector<std::string> input_names,
                const std::map<std::string, double>& parameters);
  ~ExpressionLaw() override;

  void evaluate(const double* in, double* out, const LawContext& ctx) const override;
  std::shared_ptr<Law> bind(const StateResolver& states) const override;
  std::shared_ptr<Law> make_run_copy() const override { return copy(); }
  // A new law with its own parser, bound to the same states.
  std::unique_ptr<ExpressionLaw> copy() const;
  // A copy bound to `states` (nullptr when it names none): bind() for the laws built of expressions.
  std::unique_ptr<ExpressionLaw> bound_copy(const StateResolver& states) const;
  bool depends_on_time() const override { return uses_time_; }
  bool depends_on_state() const override { return !free_names_.empty(); }
  double history_span() const override;
  double min_delay() const override;
  // Relations, sign/step (forceable) and abs/pos/min/max/clamp kinks are event functions (graph/switching.h).
  std::size_t event_count() const override;
  void event_functions(const double* in, double* g, const LawContext& ctx) const override;
  bool event_forceable(std::size_t k) const override;
  void force_event_side(std::size_t k, int side) const override;
  std::string event_description(std::size_t k) const override;
  std::string describe(const std::vector<std::string>& input_names) const override;
  const std::string& expression() const { return expression_; }

  // Names the expression uses that are neither inputs, `t`, nor parameters: to be resolved as states
  // (the states named in delay() included).
  const std::vector<std::string>& free_names() const { return free_names_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string expression_;
  std::string parsed_;  // expression_ with each delay() call replaced by its variable
  std::vector<std::string> input_names_;
  std::map<std::string, double> parameters_;
  std::vector<std::string> free_names_;
  bool uses_time_ = false;
  std::vector<std::size_t> state_refs_;  // index into x for each free name, in a bound copy
  void install_switches(const std::map<std::string, double>& parameters);
};

// A number as text for people: messages, notes, equation listings, law descriptions (6 significant
// digits unless asked). Files a program reads back use app::format_double (docs/architecture.md,
// "Numbers as text").
std::string format_number(double v, int precision = 6);

// Checks an expression's syntax and names without building a law (for loaders).
void check_expression(const std::string& expression, const std::vector<std::string>& allowed_names,
                      const std::map<std::string, double>& parameters);

// Evaluates a parameter expression that may use other parameters only. Throws std::invalid_argument.
// Remembers each thread's results by the expression and the values of the parameters it names, so a
// build that repeats an earlier one's numbers (a sweep point) parses only what changed.
double evaluate_constant_expression(const std::string& expression, const std::map<std::string, double>& parameters);
// The same, always parsing (what the memo of evaluate_constant_expression stores).
double parse_constant_expression(const std::string& expression, const std::map<std::string, double>& parameters);

}  // namespace drillbond
