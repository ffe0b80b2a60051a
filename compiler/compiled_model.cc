#include "compiler/compiled_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace drillbond {

std::optional<ProbeQuantity> probe_quantity_from_name(const std::string& name) {
  if (name == "effort") return ProbeQuantity::Effort;
  if (name == "flow") return ProbeQuantity::Flow;
  if (name == "state") return ProbeQuantity::State;
  if (name == "power") return ProbeQuantity::Power;
  return std::nullopt;
}

// ---- hot path -------------------------------------------------------------------------------

namespace {

// The nonlinear ops (sources, laws, modulated elements): shared by the op program and the lowered one.
// `law` is the run's law for op.law (RunData::op_law).
[[gnu::always_inline]] inline void run_nonlinear(const CompiledProgram::Op& op, const Law* law, double* v,
                                                 const LawContext& ctx, const std::uint32_t* args, const double* coefs,
                                                 double* lin, double* lout) {
  using OpKind = CompiledProgram::OpKind;
  switch (op.kind) {
    case OpKind::Source: {
      double out;
      law->evaluate(nullptr, &out, ctx);
      v[op.out] = op.coef * out;
      break;
    }
    case OpKind::Law1: {
      const double in = op.in_sign * v[op.in];
      double out;
      law->evaluate(&in, &out, ctx);
      v[op.out] = op.coef * out;
      break;
    }
    case OpKind::LawN: {
      const std::uint32_t n = op.arg_count;
      for (std::uint32_t k = 0; k < n; ++k) lin[k] = coefs[op.arg_begin + k] * v[args[op.arg_begin + k]];
      law->evaluate(lin, lout, ctx);
      for (std::uint32_t k = 0; k < n; ++k) v[args[op.arg_begin + n + k]] = coefs[op.arg_begin + n + k] * lout[k];
      break;
    }
    case OpKind::ModScale: {
      double r;
      law->evaluate(nullptr, &r, ctx);
      v[op.out] = r * v[op.in];
      break;
    }
    case OpKind::ModDivide: {
      double r;
      law->evaluate(nullptr, &r, ctx);
      v[op.out] = v[op.in] / r;
      break;
    }
    default: break;  // linear ops are folded into the rows
  }
}

}  // namespace

void CompiledProgram::run_all_ops(RunData& run, double t, const double* x) const {
  double* v = run.vars.data();
  std::memcpy(v, x, n_states_ * sizeof(double));
  const LawContext ctx{t, x, run.history.get()};
  const std::uint32_t* args = arg_slots_.data();
  const double* coefs = arg_coefs_.data();
  for (std::size_t k = 0; k < ops_.size(); ++k) {
    const Op& op = ops_[k];
    switch (op.kind) {
      case OpKind::Sum: {
        double s = 0.0;
        const std::uint32_t end = op.arg_begin + op.arg_count;
        for (std::uint32_t k = op.arg_begin; k < end; ++k) s += coefs[k] * v[args[k]];
        v[op.out] = s;
        break;
      }
      case OpKind::Scale: v[op.out] = op.coef * v[op.in]; break;
      case OpKind::LinearBlock: {
        const std::uint32_t nv = op.arg_count, nu = op.arg_count2;
        const std::uint32_t* outs = args + op.arg_begin;
        const std::uint32_t* ins = outs + nv;
        const double* M = block_matrix_.data() + op.in;
        for (std::uint32_t r = 0; r < nv; ++r) {
          double s = 0.0;
          for (std::uint32_t c = 0; c < nu; ++c) s += M[r * nu + c] * v[ins[c]];
          v[outs[r]] = s;
        }
        break;
      }
      default: run_nonlinear(op, run.op_law[k], v, ctx, args, coefs, run.law_in.data(), run.law_out.data()); break;
    }
  }
}

namespace {

[[gnu::always_inline]] inline double row_value(const CompiledProgram::LowRow& r, const std::uint32_t* idx,
                                               const double* coef, const double* x, const double* v) {
  double s = 0.0;
  for (std::uint32_t k = r.begin; k < r.mid; ++k) s += coef[k] * x[idx[k]];
  for (std::uint32_t k = r.mid; k < r.end; ++k) s += coef[k] * v[idx[k]];
  return s;
}

template <int W, bool Add, bool Contiguous>
void fixed_rows(const std::uint32_t* target, std::size_t n, const std::uint32_t* idx, const double* coef,
                const double* src, double* xdot) {
  double* out = Contiguous ? xdot + target[0] : xdot;
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint32_t* i = idx + r * W;
    const double* c = coef + r * W;
    double s = c[0] * src[i[0]];
    for (int j = 1; j < W; ++j) s += c[j] * src[i[j]];
    const std::size_t t = Contiguous ? r : target[r];
    if constexpr (Add) out[t] += s;
    else out[t] = s;
  }
}

template <int W, bool Add>
void fixed_rows(const CompiledProgram::XdotBlock& b, const double* src, double* xdot) {
  if (b.contiguous) fixed_rows<W, Add, true>(b.target.data(), b.rows, b.idx.data(), b.coef.data(), src, xdot);
  else fixed_rows<W, Add, false>(b.target.data(), b.rows, b.idx.data(), b.coef.data(), src, xdot);
}

template <bool Add>
void csr_rows(const std::uint32_t* target, std::size_t n, const std::uint32_t* ptr, const std::uint32_t* idx,
              const double* coef, const double* src, double* xdot) {
  for (std::size_t r = 0; r < n; ++r) {
    double s = 0.0;
    for (std::uint32_t k = ptr[r]; k < ptr[r + 1]; ++k) s += coef[k] * src[idx[k]];
    if constexpr (Add) xdot[target[r]] += s;
    else xdot[target[r]] = s;
  }
}

template <bool Add>
void block_rows(const CompiledProgram::XdotBlock& b, const double* src, double* xdot) {
  switch (b.width) {
    case 0: csr_rows<Add>(b.target.data(), b.rows, b.ptr.data(), b.idx.data(), b.coef.data(), src, xdot); break;
    case 1: fixed_rows<1, Add>(b, src, xdot); break;
    case 2: fixed_rows<2, Add>(b, src, xdot); break;
    case 3: fixed_rows<3, Add>(b, src, xdot); break;
    default: fixed_rows<4, Add>(b, src, xdot); break;
  }
}

}  // namespace

extern "C" {
static void drillbond_generated_op_callback(void* run, unsigned op, double t, const double* x, double* vars) {
  auto* model = static_cast<CompiledModel*>(run);
  model->get_program().calc_generated_op(model->upd_run_data(), op, t, x, vars);
}
}

void CompiledProgram::calc_generated_op(RunData& run, std::uint32_t op, double t, const double* x, double* vars) const {
  run_nonlinear(ops_[op], run.op_law[op], vars, LawContext{t, x, run.history.get()}, arg_slots_.data(),
                arg_coefs_.data(), run.law_in.data(), run.law_out.data());
}

void CompiledProgram::run_steps(RunData& run, double t, const double* x, const std::vector<LowStep>& steps,
                                const std::vector<LowRow>& row_list, const std::vector<std::uint32_t>& idx_list,
                                const std::vector<double>& coef_list) const {
  double* v = run.vars.data();
  const LawContext ctx{t, x, run.history.get()};
  const std::uint32_t* idx = idx_list.data();
  const double* coef = coef_list.data();
  const LowRow* rows = row_list.data();
  std::uint32_t r = 0;
  for (const LowStep& st : steps) {
    for (; r < st.row_end; ++r) v[rows[r].target] = row_value(rows[r], idx, coef, x, v);
    if (st.op != kNoOp)
      run_nonlinear(ops_[st.op], run.op_law[st.op], v, ctx, arg_slots_.data(), arg_coefs_.data(), run.law_in.data(),
                    run.law_out.data());
  }
}

void CompiledProgram::run_lowered(RunData& run, double t, const double* x, double* xdot) const {
  run_steps(run, t, x, low_steps_, low_rows_, low_idx_, low_coef_);
  if (!xdot) return;
  const double* v = run.vars.data();
  for (const XdotBlock& b : xd_blocks_) {
    const double* src = b.from_v ? v : x;
    if (b.add) block_rows<true>(b, src, xdot);
    else block_rows<false>(b, src, xdot);
  }
}

CompiledProgram::LoweredStats CompiledProgram::lowered_stats() const {
  LoweredStats st;
  for (const auto& s : low_steps_) st.nonlinear_ops += s.op != kNoOp;
  st.rows = low_rows_.size();
  st.terms = low_idx_.size();
  for (const auto& b : xd_blocks_) {
    if (!b.add) st.xdot_rows += b.rows;
    st.terms += b.idx.size();
  }
  return st;
}

void CompiledProgram::calc_derivatives(RunData& run, double t, const double* x, double* xdot) const {
  // Generated code (compiler/codegen.h) runs the same lowered program; its op callback gets the run
  // through the CompiledModel that owns `run`.
  if (run.generated_fn) {
    run.generated_fn(t, x, xdot, run.vars.data(), run.generated_coefs.data(), run.generated_owner,
                     &drillbond_generated_op_callback);
  } else {
    run_lowered(run, t, x, xdot);
  }
  if (audit_) {
    const double* v = run.vars.data();
    double supplied = 0.0, dissipated = 0.0;
    for (const auto& p : supplied_terms_) supplied += p.sign * v[p.e] * v[p.f];
    for (const auto& p : dissipated_terms_) dissipated += p.sign * v[p.e] * v[p.f];
    xdot[n_states_] = supplied;
    xdot[n_states_ + 1] = dissipated;
  }
}

void CompiledProgram::calc_event_functions(RunData& run, double t, const double* x, double* g) const {
  if (run.generated_fn) {
    run.generated_fn(t, x, nullptr, run.vars.data(), run.generated_coefs.data(), run.generated_owner,
                     &drillbond_generated_op_callback);
  } else {
    run_lowered(run, t, x, nullptr);
  }
  const double* v = run.vars.data();
  const LawContext ctx{t, x, run.history.get()};
  std::size_t k = 0;
  for (auto idx : event_ops_) {
    const Op& op = ops_[idx];
    const Law* law = run.op_law[idx];
    if (op.kind == OpKind::Source) {
      law->event_functions(nullptr, g + k, ctx);
    } else if (op.kind == OpKind::Law1) {
      const double in = op.in_sign * v[op.in];
      law->event_functions(&in, g + k, ctx);
    } else {
      for (std::uint32_t j = 0; j < op.arg_count; ++j)
        run.law_in[j] = arg_coefs_[op.arg_begin + j] * v[arg_slots_[op.arg_begin + j]];
      law->event_functions(run.law_in.data(), g + k, ctx);
    }
    k += law->event_count();
  }
}

// ---- off the hot path -----------------------------------------------------------------------

void CompiledProgram::initial_state(double* x) const { std::copy(x0_.begin(), x0_.end(), x); }

std::string CompiledProgram::state_name(std::size_t i) const {
  if (i < n_states_)
    return states_[i].name + " (" + kind_name(topology_.element(states_[i].element).kind) + " '" +
           topology_.element(states_[i].element).id + "')";
  return i == n_states_ ? "E_supplied (energy audit)" : "E_dissipated (energy audit)";
}

bool CompiledProgram::calc_analytic_jacobian(RunData& run, double t, const double*, double* J) const {
  if (!linear_) return false;
  // Linear with constant coefficients: columns by superposition, exact up to round-off.
  const std::size_t n = state_size();
  run.jac_x.assign(n, 0.0);
  run.jac_f0.assign(n, 0.0);
  run.jac_f1.assign(n, 0.0);
  calc_derivatives(run, t, run.jac_x.data(), run.jac_f0.data());
  std::fill(J, J + n * n, 0.0);
  for (std::size_t c = 0; c < n_states_; ++c) {
    run.jac_x[c] = 1.0;
    calc_derivatives(run, t, run.jac_x.data(), run.jac_f1.data());
    run.jac_x[c] = 0.0;
    for (std::size_t r = 0; r < n_states_; ++r) J[r * n + c] = run.jac_f1[r] - run.jac_f0[r];
  }
  // Audit rows/columns (quadratic in the variables) are left zero: callers drop quadrature states.
  return true;
}

const double* CompiledProgram::calc_slots(RunData& run, double t, const double* x) const {
  run_all_ops(run, t, x);
  return run.vars.data();
}

void CompiledProgram::run_probe_program(RunData& run, double t, const double* x) const {
  run_steps(run, t, x, probe_steps_, probe_rows_, probe_idx_, probe_coef_);
}

CompiledProgram::ProbeProgramStats CompiledProgram::probe_program_stats() const {
  ProbeProgramStats st;
  st.whole_op_program = probes_read_all_slots_;
  if (st.whole_op_program) return st;
  for (const auto& s : probe_steps_) st.nonlinear_ops += s.op != kNoOp;
  st.rows = probe_rows_.size();
  st.terms = probe_idx_.size();
  return st;
}

void CompiledProgram::calc_outputs(RunData& run, double t, const double* x, double* out) const {
  if (probes_read_all_slots_) run_all_ops(run, t, x);
  else run_probe_program(run, t, x);
  const double* v = run.vars.data();
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const auto& p = probes_[k];
    const auto& s = probe_slots_[k];
    switch (p.quantity) {
      case ProbeQuantity::Custom: {
        const RunView view{t, x, v, run.output_state[k].get(), run.history.get()};
        p.custom->observe(view);
        out[k] = p.custom->value(view);
        break;
      }
      case ProbeQuantity::State: out[k] = x[s.a]; break;
      case ProbeQuantity::Effort:
      case ProbeQuantity::Flow: out[k] = v[s.a]; break;
      case ProbeQuantity::Power: out[k] = v[s.a] * v[s.b]; break;
    }
  }
}

double CompiledProgram::calc_stored_energy(const RunData& run, double t, const double* x) const {
  double total = 0.0;
  const LawContext ctx{t, x, run.history.get()};
  for (std::size_t i = 0; i < n_states_;) {
    const auto& el = topology_.element(states_[i].element);
    std::size_t n = 1;
    while (i + n < n_states_ && states_[i + n].element == states_[i].element) ++n;
    // An element's states are consecutive in x: its law reads them in place (no copy, no allocation).
    total += run.law_for(el.law.get())->stored_energy(x + i, ctx);
    i += n;
  }
  return total;
}

CompiledProgram::EnergyAudit CompiledProgram::calc_energy_audit(const RunData& run, double t, const double* x) const {
  EnergyAudit a;
  a.stored = calc_stored_energy(run, t, x);
  if (audit_) {
    a.supplied = x[n_states_];
    a.dissipated = x[n_states_ + 1];
  }
  a.residual = a.stored - stored0_ - a.supplied + a.dissipated;
  return a;
}

// ---- layout ---------------------------------------------------------------------------------

std::optional<std::size_t> ModelTopology::find(const std::string& id) const {
  auto it = index_.find(id);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

ModelLayout::ModelLayout(const CompiledModel& run) : m_(run.get_program()) {}

std::optional<std::size_t> ModelLayout::element(const std::string& id) const { return m_.topology_.find(id); }
const ModelTopology& ModelLayout::topology() const { return m_.topology_; }

std::size_t ModelLayout::state_index(const std::string& id, std::size_t port) const {
  const auto e = element(id);
  if (!e) throw std::invalid_argument("unknown element '" + id + "'");
  if (m_.first_state_[*e] >= 0) {
    const auto i = static_cast<std::size_t>(m_.first_state_[*e]) + port;
    if (i < m_.states_.size() && m_.states_[i].element == *e) return i;
  }
  throw std::invalid_argument(std::string(kind_name(m_.topology_.element(*e).kind)) + " '" + id +
                              "' has no state (only C and I elements and their fields have states)");
}

std::size_t ModelLayout::bond_of(const std::string& id, std::size_t port) const {
  const auto e = element(id);
  if (!e) throw std::invalid_argument("unknown element '" + id + "'");
  const auto& bonds = m_.topology_.bonds_of(*e);
  if (port >= bonds.size()) throw std::invalid_argument("element '" + id + "' has no port " + std::to_string(port + 1));
  return bonds[port];
}

std::size_t ModelLayout::looked_up(std::uint32_t slot) const {
  if (looked_up_) looked_up_->push_back(slot);
  return slot;
}
std::size_t ModelLayout::effort_slot(const std::string& id, std::size_t port) const {
  return looked_up(m_.effort_slot_[bond_of(id, port)]);
}
std::size_t ModelLayout::flow_slot(const std::string& id, std::size_t port) const {
  return looked_up(m_.flow_slot_[bond_of(id, port)]);
}
double ModelLayout::inward_sign(const std::string& id, std::size_t port) const {
  return m_.topology_.bond(bond_of(id, port)).to == *element(id) ? 1.0 : -1.0;
}

// ---- printout -------------------------------------------------------------------------------

namespace {
std::string signed_term(double c, const std::string& name, bool first) {
  const std::string minus = first ? "-" : " - ", plus = first ? "" : " + ";
  if (c == 1.0) return plus + name;
  if (c == -1.0) return minus + name;
  return (c < 0 ? minus + format_number(-c) : plus + format_number(c)) + "*" + name;
}
}  // namespace

std::string CompiledProgram::equations_text() const {
  std::ostringstream os;
  os.precision(6);
  const auto& S = slot_names_;
  os << "model: " << topology_.element_count() << " elements, " << topology_.bond_count() << " bonds, " << n_states_
     << " states" << (audit_ ? " (+2 energy-audit quadratures)" : "") << "\n\n";
  os << "Bonds (power flows from -> to; e<n>, f<n> are the effort and flow of bond n):\n";
  for (std::size_t b = 0; b < topology_.bond_count(); ++b) {
    const auto& bond = topology_.bond(b);
    const auto side = causality_.effort_setter[b];
    const auto& setter = topology_.element(side == EffortSide::From ? bond.from : bond.to);
    os << "  " << b + 1 << ": " << topology_.element(bond.from).id << " -> " << topology_.element(bond.to).id
       << "   effort set by " << setter.id << ", flow by "
       << topology_.element(side == EffortSide::From ? bond.to : bond.from).id << "\n";
  }
  os << "\nStates:\n";
  for (const auto& s : states_)
    os << "  " << s.name << "  " << (s.momentum ? "momentum of " : "displacement of ")
       << kind_name(topology_.element(s.element).kind) << " '" << topology_.element(s.element).id << "'\n";
  if (!alias_notes_.empty()) {
    os << "\nJunction identities:\n";
    for (const auto& a : alias_notes_) os << "  " << a << "\n";
  }
  os << "\nEquations, in evaluation order:\n";
  for (std::size_t k = 0; k < ops_.size(); ++k) {
    const Op& op = ops_[k];
    const auto& el = topology_.element(op.element);
    const std::string tag = std::string("    [") + kind_name(el.kind) + " " + el.id + "]";
    switch (op.kind) {
      case OpKind::Source:
        os << "  " << S[op.out] << " = " << (op.coef < 0 ? "-(" : "") << op.law->describe({})
           << (op.coef < 0 ? ")" : "") << tag << "\n";
        break;
      case OpKind::Law1: {
        const std::string in = (op.in_sign < 0 ? "(-" + S[op.in] + ")" : S[op.in]);
        os << "  " << S[op.out] << " = " << (op.coef < 0 ? "-(" : "") << op.law->describe({in})
           << (op.coef < 0 ? ")" : "") << tag << "\n";
        break;
      }
      case OpKind::LawN: {
        std::vector<std::string> ins;
        for (std::uint32_t j = 0; j < op.arg_count; ++j) ins.push_back(S[arg_slots_[op.arg_begin + j]]);
        os << "  (";
        for (std::uint32_t j = 0; j < op.arg_count; ++j)
          os << (j ? ", " : "") << S[arg_slots_[op.arg_begin + op.arg_count + j]];
        os << ") = " << op.law->describe(ins) << tag << "\n";
        break;
      }
      case OpKind::Sum: {
        os << "  " << S[op.out] << " = ";
        if (op.arg_count == 0) os << "0";
        for (std::uint32_t j = 0; j < op.arg_count; ++j)
          os << signed_term(arg_coefs_[op.arg_begin + j], S[arg_slots_[op.arg_begin + j]], j == 0);
        os << tag << "\n";
        break;
      }
      case OpKind::Scale:
        if (op.law) {  // a linear constitutive law, printed as the user wrote it
          const std::string in = (op.in_sign < 0 ? "(-" + S[op.in] + ")" : S[op.in]);
          os << "  " << S[op.out] << " = " << (op.arg_count2 ? "-(" : "") << op.law->describe({in})
             << (op.arg_count2 ? ")" : "") << tag << "\n";
        } else {
          os << "  " << S[op.out] << " = " << signed_term(op.coef, S[op.in], true) << tag << "\n";
        }
        break;
      case OpKind::ModScale:
        os << "  " << S[op.out] << " = (" << op.law->describe({}) << ") * " << S[op.in] << tag << "\n";
        break;
      case OpKind::ModDivide:
        os << "  " << S[op.out] << " = " << S[op.in] << " / (" << op.law->describe({}) << ")" << tag << "\n";
        break;
      case OpKind::LinearBlock: {
        os << "  " << op_notes_[k] << ":\n";
        const std::uint32_t nv = op.arg_count, nu = op.arg_count2;
        for (std::uint32_t r = 0; r < nv; ++r) {
          os << "    " << S[arg_slots_[op.arg_begin + r]] << " = ";
          bool first = true;
          for (std::uint32_t c = 0; c < nu; ++c) {
            const double m = block_matrix_[op.in + r * nu + c];
            if (m == 0.0) continue;
            os << signed_term(m, S[arg_slots_[op.arg_begin + nv + c]], first);
            first = false;
          }
          if (first) os << "0";
          os << "\n";
        }
        break;
      }
    }
  }
  os << "\nState equations:\n";
  for (std::size_t i = 0; i < n_states_; ++i)
    os << "  d" << states_[i].name << "/dt = " << signed_term(deriv_sign_[i], S[deriv_slot_[i]], true) << "\n";
  if (audit_) {
    os << "  dE_supplied/dt =";
    if (supplied_terms_.empty()) os << " 0";
    bool first = true;
    for (const auto& p : supplied_terms_) {
      os << " " << signed_term(p.sign, S[p.e] + "*" + S[p.f], first);
      first = false;
    }
    os << "\n  dE_dissipated/dt =";
    if (dissipated_terms_.empty()) os << " 0";
    first = true;
    for (const auto& p : dissipated_terms_) {
      os << " " << signed_term(p.sign, S[p.e] + "*" + S[p.f], first);
      first = false;
    }
    os << "\n";
  }
  return os.str();
}

// ---- run data and runs ----------------------------------------------------------------------

RunData::RunData(const CompiledProgram& program)
    : vars(program.slot_count(), 0.0),
      law_in(program.law_scratch_size_, 0.0),
      law_out(program.law_scratch_size_, 0.0),
      op_law(program.ops_.size(), nullptr),
      output_state(program.probes_.size()) {
  // A law that keeps evaluation state gets one copy per run; the others are shared as they are.
  auto own_law = [this](const Law* shared) -> const Law* {
    if (!shared) return nullptr;
    for (const auto& [from, copy] : copies_)
      if (from == shared) return copy.get();
    LawPtr copy = shared->make_run_copy();
    if (!copy) return shared;
    copies_.emplace_back(shared, copy);
    return copy.get();
  };
  for (std::size_t k = 0; k < program.ops_.size(); ++k) op_law[k] = own_law(program.ops_[k].law);
  for (const auto& el : program.topology_.elements()) own_law(el.law.get());
  for (std::size_t k = 0; k < program.probes_.size(); ++k)
    if (program.probes_[k].custom) output_state[k] = program.probes_[k].custom->make_state();
  double span = 0;
  for (const auto& op : program.ops_) {
    if (!op.law) continue;
    span = std::max(span, op.law->history_span());
    if (const double d = op.law->min_delay(); d > 0)
      delay_step_limit = delay_step_limit > 0 ? std::min(delay_step_limit, d) : d;
  }
  // Empty until the integrator hands it the start: delay laws read the current state until then.
  if (span > 0) history = std::make_unique<StateHistory>(program.state_size(), span);
}

const Law* RunData::law_for(const Law* shared) const {
  for (const auto& [from, copy] : copies_)
    if (from == shared) return copy.get();
  return shared;
}

std::unique_ptr<CompiledModel> CompiledModel::compile(BondGraph graph, std::vector<ProbeSpec> probes,
                                                      const CompileOptions& options) {
  return std::make_unique<CompiledModel>(CompiledProgram::compile(std::move(graph), std::move(probes), options));
}

CompiledModel::CompiledModel(std::shared_ptr<const CompiledProgram> program)
    : program_(std::move(program)), run_(*program_) {
  run_.generated_owner = this;
}

}  // namespace drillbond
