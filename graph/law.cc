#include "graph/law.h"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <deque>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "graph/switching.h"
#include "numerics/state_history.h"

namespace drillbond {

namespace {

// Adaptive Simpson on [a, b]; the integrand is smooth except at contact kinks, which the
// subdivision finds. Only used off the hot path (energy audit at output times).
template <class F>
double adaptive_simpson(const F& f, double a, double b, double fa, double fm, double fb, double whole, double tol,
                        int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::fabs(delta) <= 15.0 * tol) return left + right + delta / 15.0;
  return adaptive_simpson(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         adaptive_simpson(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

double fn_sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }
double fn_pos(double x) { return x > 0 ? x : 0.0; }
double fn_step(double x) { return x > 0 ? 1.0 : 0.0; }
double fn_clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

const char* kNameChars = "0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.";

void configure(mu::Parser& p) {
  p.DefineNameChars(kNameChars);
  p.DefineConst("pi", std::numbers::pi);
  p.DefineFun("pos", fn_pos);
  p.DefineFun("step", fn_step);
  p.DefineFun("clamp", fn_clamp);
  try {
    p.DefineFun("sign", fn_sign);
  } catch (const mu::Parser::exception_type&) {
    // muParser builds sign() in; keep its definition.
  }
}

double* collect_variable(const char* name, void* user);

struct Collector {
  std::deque<double> storage;
  std::vector<std::string> names;
};

double* collect_variable(const char* name, void* user) {
  auto* c = static_cast<Collector*>(user);
  c->names.emplace_back(name);
  c->storage.push_back(0.0);
  return &c->storage.back();
}

// One delay(S, tau) call of an expression: the state it reads and its constant delay.
struct DelayCall {
  std::string state;
  double tau = 0;
  std::string variable;  // "__delay<k>": what the call is replaced by in the parsed expression
};

bool is_name_char(char c) { return c != '\0' && std::strchr(kNameChars, c) != nullptr; }

// Replaces every delay(S, tau) of `expression` by a variable __delay<k> and lists the calls. S must be a
// name (a state: inputs, t and parameters are refused); tau a constant expression of parameters, >= 0.
// Throws std::invalid_argument naming the call.
std::string rewrite_delays(const std::string& expression, const std::map<std::string, double>& parameters,
                           const std::vector<std::string>& input_names, std::vector<DelayCall>& calls) {
  static const std::string kName = "delay";
  std::string out;
  std::size_t pos = 0;
  for (;;) {
    std::size_t at = expression.find(kName, pos);
    while (at != std::string::npos && at > 0 && is_name_char(expression[at - 1])) at = expression.find(kName, at + 1);
    if (at == std::string::npos) break;
    std::size_t p = at + kName.size();
    while (p < expression.size() && std::isspace(static_cast<unsigned char>(expression[p]))) ++p;
    if (p >= expression.size() || expression[p] != '(') {  // a longer name that starts with "delay"
      out += expression.substr(pos, p - pos);
      pos = p;
      continue;
    }
    // The arguments up to the matching ')'.
    int depth = 0;
    std::size_t close = p, comma = std::string::npos;
    for (; close < expression.size(); ++close) {
      const char c = expression[close];
      if (c == '(') ++depth;
      if (c == ')' && --depth == 0) break;
      if (c == ',' && depth == 1 && comma == std::string::npos) comma = close;
    }
    const std::string call = expression.substr(at, close < expression.size() ? close - at + 1 : std::string::npos);
    if (close >= expression.size() || comma == std::string::npos)
      throw std::invalid_argument("\"" + call + "\": write delay(state, tau), e.g. delay(C1.state, 0.5)");
    auto trim = [](std::string v) {
      const auto a = v.find_first_not_of(" \t\n"), b = v.find_last_not_of(" \t\n");
      return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
    };
    DelayCall d;
    d.state = trim(expression.substr(p + 1, comma - p - 1));
    const std::string tau_text = trim(expression.substr(comma + 1, close - comma - 1));
    bool name = !d.state.empty() && !std::isdigit(static_cast<unsigned char>(d.state[0]));
    for (char c : d.state) name = name && is_name_char(c);
    const bool input = std::find(input_names.begin(), input_names.end(), d.state) != input_names.end();
    if (!name || input || d.state == "t" || parameters.count(d.state))
      throw std::invalid_argument("in \"" + call + "\": '" + d.state +
                                  "' is not a state; delay() reads a state's past (a name like C1.state)");
    try {
      d.tau = evaluate_constant_expression(tau_text, parameters);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("in \"" + call +
                                  "\": the delay must be a constant (numbers and parameters): " + e.what());
    }
    if (!(d.tau >= 0))
      throw std::invalid_argument("in \"" + call + "\": the delay tau = " + format_number(d.tau) + " is negative");
    d.variable = "__delay" + std::to_string(calls.size());
    out += expression.substr(pos, at - pos) + d.variable;
    calls.push_back(d);
    pos = close + 1;
  }
  return calls.empty() ? expression : out + expression.substr(pos);
}

}  // namespace

std::string format_number(double v, int precision) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

double Law::stored_energy(const double* in, const LawContext& ctx) const {
  const std::size_t n = inputs();
  if (n == 0 || outputs() != n) return 0.0;
  std::vector<double> point(n), out(n);
  auto power_along = [&](double s) {
    for (std::size_t i = 0; i < n; ++i) point[i] = s * in[i];
    evaluate(point.data(), out.data(), ctx);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += out[i] * in[i];
    return sum;
  };
  const double fa = power_along(0.0), fm = power_along(0.5), fb = power_along(1.0);
  const double whole = (fa + 4.0 * fm + fb) / 6.0;
  const double scale = std::fabs(whole) + std::fabs(fb) + 1e-300;
  return adaptive_simpson(power_along, 0.0, 1.0, fa, fm, fb, whole, 1e-11 * scale, 40);
}

LinearLaw::LinearLaw(double gain, bool print_as_division) : Law(1, 1), gain_(gain), divide_(print_as_division) {}

std::string LinearLaw::describe(const std::vector<std::string>& names) const {
  const std::string x = names.empty() ? "x" : names[0];
  if (divide_ && gain_ != 0.0) return x + " / " + format_number(1.0 / gain_);
  return format_number(gain_) + " * " + x;
}

std::string ConstantLaw::describe(const std::vector<std::string>&) const { return format_number(value_); }

LawPtr time_average_law(const Law& law) {
  if (!law.depends_on_time() || law.inputs() != 0 || law.outputs() != 1) return nullptr;
  const auto mean = law.time_average();
  return mean ? std::make_shared<ConstantLaw>(*mean) : nullptr;
}

struct ExpressionLaw::Impl {
  mu::Parser parser;
  Collector collector;
  std::vector<double*> input_slots;  // where evaluate() writes each input
  double* time_slot = nullptr;
  std::vector<double*> state_slots;  // one per free name
  // Switches: their functions g_k (parsers over the same variables) and the forcing variables.
  std::vector<ExpressionSwitch> switches;
  std::deque<double> force;  // one per switch, stable addresses for muParser
  std::vector<std::unique_ptr<mu::Parser>> switch_parsers;
  // delay(S, tau) calls: the parser variable each writes, and S's position among the free names.
  std::vector<DelayCall> delays;
  std::vector<double*> delay_slots;
  std::vector<std::size_t> delay_free_index;
  void set_inputs(const double* in, const LawContext& ctx, const std::vector<std::size_t>& refs) {
    for (std::size_t i = 0; i < input_slots.size(); ++i)
      if (input_slots[i]) *input_slots[i] = in[i];
    if (time_slot) *time_slot = ctx.t;
    for (std::size_t k = 0; k < refs.size(); ++k)
      if (state_slots[k]) *state_slots[k] = ctx.x[refs[k]];
    if (refs.empty()) return;  // unbound: only a constant evaluation, which delay() is not part of
    for (std::size_t k = 0; k < delays.size(); ++k) {
      const std::size_t i = refs[delay_free_index[k]];
      const bool past = ctx.history && !ctx.history->empty() && delays[k].tau > 0;
      *delay_slots[k] = past ? ctx.history->value(i, ctx.t - delays[k].tau) : ctx.x[i];
    }
  }
};

ExpressionLaw::ExpressionLaw(std::string expression, std::vector<std::string> input_names,
                             const std::map<std::string, double>& parameters)
    : Law(input_names.size(), 1),
      impl_(std::make_unique<Impl>()),
      expression_(std::move(expression)),
      input_names_(std::move(input_names)),
      parameters_(parameters) {
  auto& p = impl_->parser;
  auto& delays = impl_->delays;
  parsed_ = rewrite_delays(expression_, parameters, input_names_, delays);
  try {
    configure(p);
    for (const auto& [name, value] : parameters) p.DefineConst(name, value);
    p.SetVarFactory(collect_variable, &impl_->collector);
    p.SetExpr(parsed_);
    p.Eval();  // parses, creating variables through the factory
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument("in expression \"" + expression_ + "\": " + e.GetMsg());
  }
  const auto& names = impl_->collector.names;
  impl_->input_slots.assign(input_names_.size(), nullptr);
  impl_->delay_slots.assign(delays.size(), nullptr);
  for (std::size_t k = 0; k < names.size(); ++k) {
    double* slot = &impl_->collector.storage[k];
    const auto delay =
        std::find_if(delays.begin(), delays.end(), [&](const DelayCall& d) { return d.variable == names[k]; });
    if (delay != delays.end()) {
      impl_->delay_slots[static_cast<std::size_t>(delay - delays.begin())] = slot;
      continue;
    }
    bool matched = false;
    for (std::size_t i = 0; i < input_names_.size(); ++i) {
      if (names[k] == input_names_[i]) {
        impl_->input_slots[i] = slot;
        matched = true;
      }
    }
    if (matched) continue;
    if (names[k] == "t") {
      impl_->time_slot = slot;
      uses_time_ = true;
      continue;
    }
    free_names_.push_back(names[k]);
    impl_->state_slots.push_back(slot);
  }
  // The delayed states are resolved with the others; a name read only through delay() has no slot.
  for (const auto& d : delays) {
    auto it = std::find(free_names_.begin(), free_names_.end(), d.state);
    if (it == free_names_.end()) {
      free_names_.push_back(d.state);
      impl_->state_slots.push_back(nullptr);
      it = free_names_.end() - 1;
    }
    impl_->delay_free_index.push_back(static_cast<std::size_t>(it - free_names_.begin()));
  }
  int n_results = 0;
  p.Eval(n_results);
  if (n_results < 1) throw std::invalid_argument("expression \"" + expression_ + "\" yields no value");
  install_switches(parameters);
}

// Routes the expression through its switches (graph/switching.h): the main parser evaluates the
// rewritten expression (identical to the original while no switch is forced), one parser per switch
// evaluates g_k. Anything the switch parsers cannot read leaves the law without switches.
void ExpressionLaw::install_switches(const std::map<std::string, double>& parameters) {
  auto found = find_switches(parsed_);
  if (found.switches.empty()) return;
  auto& im = *impl_;
  try {
    for (const auto& sw : found.switches) {
      im.force.push_back(0.0);
      if (sw.forceable) im.parser.DefineVar(sw.force_variable, &im.force.back());
    }
    std::vector<std::unique_ptr<mu::Parser>> parsers;
    for (const auto& sw : found.switches) {
      auto gp = std::make_unique<mu::Parser>();
      configure(*gp);
      for (const auto& [name, value] : parameters) gp->DefineConst(name, value);
      for (std::size_t k = 0; k < im.collector.names.size(); ++k)
        gp->DefineVar(im.collector.names[k], &im.collector.storage[k]);
      for (std::size_t k = 0; k < found.switches.size(); ++k)
        if (found.switches[k].forceable) gp->DefineVar(found.switches[k].force_variable, &im.force[k]);
      gp->SetExpr(sw.function);
      gp->Eval();
      parsers.push_back(std::move(gp));
    }
    im.parser.SetExpr(found.rewritten);
    im.parser.Eval();
    im.switch_parsers = std::move(parsers);
    im.switches = std::move(found.switches);
  } catch (const mu::Parser::exception_type&) {
    im.parser.SetExpr(parsed_);
    im.switch_parsers.clear();
    im.switches.clear();
  }
}

std::size_t ExpressionLaw::event_count() const { return impl_->switches.size(); }

double ExpressionLaw::history_span() const {
  double span = 0;
  for (const auto& d : impl_->delays) span = std::max(span, d.tau);
  return span;
}

double ExpressionLaw::min_delay() const {
  double shortest = 0;
  for (const auto& d : impl_->delays)
    if (d.tau > 0) shortest = shortest > 0 ? std::min(shortest, d.tau) : d.tau;
  return shortest;
}

void ExpressionLaw::event_functions(const double* in, double* g, const LawContext& ctx) const {
  impl_->set_inputs(in, ctx, state_refs_);
  for (std::size_t k = 0; k < impl_->switch_parsers.size(); ++k) g[k] = impl_->switch_parsers[k]->Eval();
}

bool ExpressionLaw::event_forceable(std::size_t k) const {
  return k < impl_->switches.size() && impl_->switches[k].forceable;
}

void ExpressionLaw::force_event_side(std::size_t k, int side) const {
  if (event_forceable(k)) impl_->force[k] = static_cast<double>(side);
}

std::string ExpressionLaw::event_description(std::size_t k) const {
  return k < impl_->switches.size() ? impl_->switches[k].source : std::string();
}

ExpressionLaw::~ExpressionLaw() = default;

std::unique_ptr<ExpressionLaw> ExpressionLaw::copy() const {
  auto law = std::make_unique<ExpressionLaw>(expression_, input_names_, parameters_);
  law->state_refs_ = state_refs_;
  return law;
}

std::shared_ptr<Law> ExpressionLaw::bind(const StateResolver& states) const { return bound_copy(states); }

std::unique_ptr<ExpressionLaw> ExpressionLaw::bound_copy(const StateResolver& states) const {
  if (free_names_.empty()) return nullptr;
  auto law = copy();
  law->state_refs_.clear();
  for (const auto& name : free_names_) {
    auto idx = states.find_state(name);
    const bool delayed =
        std::any_of(impl_->delays.begin(), impl_->delays.end(), [&](const DelayCall& d) { return d.state == name; });
    if (!idx && delayed) {
      std::string known;
      for (const auto& s : states.state_names()) known += (known.empty() ? "" : ", ") + s;
      throw std::invalid_argument(
          "delay() of '" + name + "' in expression \"" + expression_ +
          "\": not a state; delay() reads a state's past (states: " + (known.empty() ? "none" : known) + ")");
    }
    if (!idx) {
      std::string known;
      for (const auto& s : states.state_names()) known += (known.empty() ? "" : ", ") + s;
      throw std::invalid_argument("unknown name '" + name + "' in expression \"" + expression_ +
                                  "\"; an expression may use " +
                                  (input_names_.empty() ? std::string() : "its input '" + input_names_[0] + "', ") +
                                  "'t', parameters and states (" + (known.empty() ? "none" : known) + ")");
    }
    law->state_refs_.push_back(*idx);
  }
  return law;
}

void ExpressionLaw::evaluate(const double* in, double* out, const LawContext& ctx) const {
  impl_->set_inputs(in, ctx, state_refs_);
  out[0] = impl_->parser.Eval();
}

std::string ExpressionLaw::describe(const std::vector<std::string>& names) const {
  // Print the user's formula and say which bond variable stands for the input name.
  std::string s = expression_;
  for (std::size_t i = 0; i < input_names_.size() && i < names.size(); ++i)
    s += "  [" + input_names_[i] + " = " + names[i] + "]";
  return s;
}

void check_expression(const std::string& expression, const std::vector<std::string>& allowed_names,
                      const std::map<std::string, double>& parameters) {
  ExpressionLaw law(expression, {}, parameters);
  for (const auto& n : law.free_names()) {
    bool ok = n == "t";
    for (const auto& a : allowed_names) ok = ok || a == n;
    if (!ok) throw std::invalid_argument("unknown name '" + n + "' in expression \"" + expression + "\"");
  }
}

namespace {

// The result of a constant expression is a function of its text and of the values of the
// parameters it names (muParser folds the constants it is given; the others do not take part).
// Parsing costs ~10 us, most of a sweep case's build (docs/performance.md, section 11), so each
// thread remembers the values it computed, keyed by the text and the names' values: a sweep point
// re-evaluates only the expressions whose inputs changed, and gets the same bits as a fresh parse.
class ConstantExpressionMemo {
 public:
  // Every maximal run of name characters that starts like a name (not inside a number): a
  // superset of the parameters muParser reads, so two keys that are equal mean equal inputs.
  static void append_key(const std::string& expression, const std::map<std::string, double>& parameters,
                         std::string& key) {
    key.assign(expression);
    key.push_back('\0');
    const std::size_t n = expression.size();
    for (std::size_t i = 0; i < n;) {
      const unsigned char c = static_cast<unsigned char>(expression[i]);
      if (std::isdigit(c) || c == '.') {
        while (i < n && (std::isdigit(static_cast<unsigned char>(expression[i])) || expression[i] == '.')) ++i;
        if (i < n && (expression[i] == 'e' || expression[i] == 'E')) {
          std::size_t j = i + 1;
          if (j < n && (expression[j] == '+' || expression[j] == '-')) ++j;
          if (j < n && std::isdigit(static_cast<unsigned char>(expression[j]))) {
            i = j;
            while (i < n && std::isdigit(static_cast<unsigned char>(expression[i]))) ++i;
          }
        }
        continue;
      }
      if (!std::isalpha(c) && c != '_') {
        ++i;
        continue;
      }
      const std::size_t begin = i;
      while (i < n && std::strchr(kNameChars, expression[i]) && expression[i] != '\0') ++i;
      const auto it = parameters.find(expression.substr(begin, i - begin));
      if (it == parameters.end()) {
        key.push_back('-');
        continue;
      }
      char bits[sizeof(double)];
      std::memcpy(bits, &it->second, sizeof bits);
      key.push_back('+');
      key.append(bits, sizeof bits);
    }
  }
  const double* find(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? nullptr : &it->second;
  }
  void store(const std::string& key, double value) {
    if (values_.size() >= kMaxEntries) values_.clear();  // bounds a long-lived process's memory
    values_.emplace(key, value);
  }

 private:
  static constexpr std::size_t kMaxEntries = 1u << 16;
  std::unordered_map<std::string, double> values_;
};

}  // namespace

double evaluate_constant_expression(const std::string& expression, const std::map<std::string, double>& parameters) {
  thread_local ConstantExpressionMemo memo;
  thread_local std::string key;
  ConstantExpressionMemo::append_key(expression, parameters, key);
  if (const double* v = memo.find(key)) return *v;
  const double v = parse_constant_expression(expression, parameters);
  memo.store(key, v);
  return v;
}

double parse_constant_expression(const std::string& expression, const std::map<std::string, double>& parameters) {
  ExpressionLaw law(expression, {}, parameters);
  if (!law.free_names().empty() || law.depends_on_time()) {
    const std::string name = law.free_names().empty() ? std::string("t") : law.free_names().front();
    // muParser reads a number it cannot represent (1e999) as a name: say what it really is.
    if (!name.empty() && (std::isdigit(static_cast<unsigned char>(name[0])) || name[0] == '.'))
      throw std::invalid_argument("number '" + name + "' in \"" + expression + "\" is out of range (not finite)");
    throw std::invalid_argument("unknown name '" + name + "' in \"" + expression +
                                "\" (a number here may use parameters only)");
  }
  double v = 0.0;
  law.evaluate(nullptr, &v, LawContext{});
  if (!std::isfinite(v)) throw std::invalid_argument("\"" + expression + "\" does not evaluate to a finite number");
  return v;
}

}  // namespace drillbond
