#pragma once
// A bond graph compiled once into an immutable CompiledProgram, and the per-run data (RunData) a run
// of it writes; CompiledModel is one run: the OdeSystem over (const program, run data).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "graph/bond_graph.h"
#include "graph/causality.h"
#include "numerics/ode_system.h"
#include "numerics/state_history.h"

namespace drillbond {

class CompiledProgram;
class CompiledModel;
class RunData;
class GeneratedRhs;  // compiler/codegen.h: a loaded, compiled RHS (shared, immutable)

// The C entry points of generated code (compiler/codegen.h). `run` is the CompiledModel (the run) that
// called it; the generated RHS calls `op` for every nonlinear op (laws, sources, modulated ratios) of
// the lowered program.
extern "C" {
typedef void (*GeneratedOpFn)(void* run, unsigned op, double t, const double* x, double* vars);
typedef void (*GeneratedRhsFn)(double t, const double* x, double* xdot, double* vars, const double* coefs, void* run,
                               GeneratedOpFn op);
}

// What the compiled program keeps of the bond graph: names, kinds, origins and laws of the elements
// and the ends of the bonds, for printouts, probes and DOT. Not the graph itself (no Boost, no
// initial values): later stages read this, never the BondGraph.
struct ElementInfo {
  std::string id;
  ElementKind kind = ElementKind::Zero;
  SourceLocation where;
  std::string origin;
  LawPtr law, inverse;
};

class ModelTopology {
 public:
  std::optional<std::size_t> find(const std::string& id) const;
  const ElementInfo& element(std::size_t i) const { return elements_[i]; }
  const Bond& bond(std::size_t b) const { return bonds_[b]; }
  std::size_t element_count() const { return elements_.size(); }
  std::size_t bond_count() const { return bonds_.size(); }
  const std::vector<ElementInfo>& elements() const { return elements_; }
  const std::vector<Bond>& bonds() const { return bonds_; }
  // Bonds attached to an element, in declaration order (the port order of fields).
  const std::vector<std::size_t>& bonds_of(std::size_t element) const { return bonds_of_[element]; }

 private:
  friend class ModelCompiler;
  std::vector<ElementInfo> elements_;
  std::vector<Bond> bonds_;
  std::vector<std::vector<std::size_t>> bonds_of_;
  std::unordered_map<std::string, std::size_t> index_;
};

// Read-only view of a compiled program's layout, for output functions to find what they read.
class ModelLayout {
 public:
  explicit ModelLayout(const CompiledProgram& m) : m_(m) {}
  explicit ModelLayout(const CompiledModel& run);  // the layout of the run's program
  std::optional<std::size_t> element(const std::string& id) const;
  // Index in x of an element's state (port k of a field). Throws std::invalid_argument.
  std::size_t state_index(const std::string& element_id, std::size_t port = 0) const;
  // Slots in RunView::vars of the effort / flow on an element's bond (one-port elements, or port k).
  // The slots a probe's output looks up in bind() are the ones its output samples compute.
  std::size_t effort_slot(const std::string& element_id, std::size_t port = 0) const;
  std::size_t flow_slot(const std::string& element_id, std::size_t port = 0) const;
  // +1 when the bond of that port points into the element (flow read is the flow into it).
  double inward_sign(const std::string& element_id, std::size_t port = 0) const;
  const ModelTopology& topology() const;

 private:
  friend class CompiledProgram;
  // The layout probes bind with: effort_slot() and flow_slot() append what they return to `looked_up`.
  ModelLayout(const CompiledProgram& m, std::vector<std::uint32_t>& looked_up) : m_(m), looked_up_(&looked_up) {}
  std::size_t bond_of(const std::string& element_id, std::size_t port) const;
  std::size_t looked_up(std::uint32_t slot) const;
  const CompiledProgram& m_;
  std::vector<std::uint32_t>* looked_up_ = nullptr;
};

// What a stateful output remembers between output times (an impact count). One per run, made by
// OutputFunction::make_state(); the output function itself stays immutable and shared.
class OutputState {
 public:
  virtual ~OutputState() = default;
};

// Everything an output may read at one output time.
struct RunView {
  double t = 0.0;
  const double* x = nullptr;              // states (incl. audit states at the end)
  const double* vars = nullptr;           // every effort and flow slot, after the program ran
  OutputState* state = nullptr;           // this output's state in this run (null unless make_state() made one)
  const StateHistory* history = nullptr;  // the run's state history (delay laws), else null
};

// A derived output (a component's "contact.displacement"): bound once at compile time, then
// evaluated at output times by any number of runs at once.
class OutputFunction {
 public:
  virtual ~OutputFunction() = default;
  virtual void bind(const ModelLayout& layout) = 0;  // throws std::invalid_argument
  // Fresh per-run state for outputs that remember earlier samples; nullptr (default) for the others.
  virtual std::unique_ptr<OutputState> make_state() const { return nullptr; }
  // Called once per output time, in time order, before value(): updates run.state.
  virtual void observe(const RunView& /*run*/) const {}
  virtual double value(const RunView& run) const = 0;
  // At an output sample, RunView::vars holds the slots that bind() looked up (ModelLayout::effort_slot,
  // flow_slot): only those are computed (the probe program); other slots hold whatever an earlier
  // evaluation left. An output that reads vars at slots it did not look up returns false, and every
  // slot is then computed before it (the whole op program, as calc_slots()).
  virtual bool reads_only_looked_up_slots() const { return true; }
};

enum class ProbeQuantity { Effort, Flow, State, Power, Custom };
std::optional<ProbeQuantity> probe_quantity_from_name(const std::string& name);

struct ProbeSpec {
  std::string name;
  ProbeQuantity quantity = ProbeQuantity::State;
  std::string element;                     // for Effort/Flow/State/Power
  std::shared_ptr<OutputFunction> custom;  // for Custom
  SourceLocation where;
};

// What compiles of graphs with the same structure share (a sweep's points, a Campbell chart's
// speeds): the causal assignment, keyed by the structure it depends on (element ids and kinds,
// which laws exist, their port counts and whether they are linear, the bonds). A point whose numbers
// change re-binds its laws and coefficients; a point whose structure changes (a mode count) gets its
// own entry. Thread-safe: one cache serves a sweep's threads.
class CompileCache {
 public:
  std::size_t hits() const;    // compiles that reused a causal assignment
  std::size_t misses() const;  // compiles that ran the causality assignment
  std::size_t structures() const;

 private:
  friend class ModelCompiler;
  std::shared_ptr<const CausalAssignment> find(const std::string& structure) const;
  void store(const std::string& structure, std::shared_ptr<const CausalAssignment> causality);
  struct Impl;
  std::shared_ptr<Impl> impl_ = make_impl();
  static std::shared_ptr<Impl> make_impl();
};

struct CompileOptions {
  bool energy_audit = true;             // append the two audit quadratures E_supplied, E_dissipated
  std::shared_ptr<CompileCache> cache;  // optional: reuse structure-only results of earlier compiles
};

struct StateInfo {
  std::size_t element = 0;  // index in the graph
  std::size_t port = 0;     // field port
  bool momentum = false;    // p of an I, else q of a C
  std::string name;         // "q_C1", "p_L"
};

// A bond graph compiled once into a flat, immutable program of assignments (MuJoCo's mjModel):
// states, bond-variable slots and ops ordered so that one pass computes every effort and flow from
// the states and time. Everything a run changes lives in RunData (MuJoCo's mjData); every method
// here is const and the program is shared by any number of runs and threads. The derivative pass
// does no look-ups, no string handling and no heap allocation.
class CompiledProgram {
 public:
  // Compile phases: check ports, assign causality, alias junction variables, emit one op per
  // computed variable, order them (topological order of the causal dependency graph), solve linear
  // algebraic loops (strong components), bind laws and probes. All-or-nothing: throws ModelError.
  static std::shared_ptr<const CompiledProgram> compile(BondGraph graph, std::vector<ProbeSpec> probes = {},
                                                        const CompileOptions& options = {});

  std::size_t state_size() const { return n_states_ + (audit_ ? 2 : 0); }
  void initial_state(double* x) const;
  std::size_t event_count() const { return n_events_; }
  std::string state_name(std::size_t i) const;
  std::size_t physical_state_count() const { return n_states_; }
  std::size_t slot_count() const { return slot_names_.size(); }
  const std::vector<StateInfo>& states() const { return states_; }
  const ModelTopology& topology() const { return topology_; }
  const CausalAssignment& causality() const { return causality_; }
  bool has_energy_audit() const { return audit_; }
  bool is_linear() const { return linear_; }
  std::size_t op_count() const { return ops_.size(); }
  // Size of the lowered run-time program of derivatives() (benchmarks, diagnostics).
  struct LoweredStats {
    std::size_t nonlinear_ops = 0, rows = 0, xdot_rows = 0, terms = 0;
  };
  LoweredStats lowered_stats() const;
  // Size of the probe program of calc_outputs() (compiler/lowering.cc): the slice of the lowered program
  // that the probes read, or the whole op program when an output reads slots it did not look up.
  struct ProbeProgramStats {
    bool whole_op_program = false;
    std::size_t nonlinear_ops = 0, rows = 0, terms = 0;
  };
  ProbeProgramStats probe_program_stats() const;
  // CPU time of the compiling thread in compile() (benchmarks: build vs compile cost).
  double compile_cpu_seconds() const { return compile_cpu_seconds_; }
  // C source of the lowered program (defined in compiler/codegen.cc) and the coefficients it reads
  // from its argument c[]: the source depends on the structure only, never on a coefficient's value.
  // annotate: a comment per line with its slot's name and its coefficients' values (`drillbond codegen`).
  struct GeneratedCode {
    std::string source;
    std::vector<double> coefficients;
  };
  GeneratedCode generated_code(bool annotate = false) const;
  // Probes, in declaration order.
  std::size_t probe_count() const { return probes_.size(); }
  const ProbeSpec& probe(std::size_t k) const { return probes_[k]; }
  // The causal assignment and the equations in evaluation order, with element names.
  std::string equations_text() const;

  // ---- run time: every call reads this program and writes only `run` ----
  void calc_derivatives(RunData& run, double t, const double* x, double* xdot) const;
  void calc_event_functions(RunData& run, double t, const double* x, double* g) const;
  // Forceable switches (compiler/event_sides.cc): global event k is one law's own switch. The side is
  // held by the run's copy of that law (RunData::op_law), never by the program's.
  bool event_forceable(std::size_t k) const;
  void force_event_side(RunData& run, std::size_t k, int side) const;
  std::string event_name(std::size_t k) const;  // "S: x >= 1" (element and switch)
  bool calc_analytic_jacobian(RunData& run, double t, const double* x, double* J) const;
  // One output sample: runs the probe program (what the probes read), lets stateful outputs observe,
  // writes probe values.
  void calc_outputs(RunData& run, double t, const double* x, double* out) const;
  // Runs every op at (t, x) and returns run.vars: every effort and flow slot (for outputs read
  // outside a run, e.g. reactions at a static state).
  const double* calc_slots(RunData& run, double t, const double* x) const;
  // Runs nonlinear op ops_[op] on vars (the generated code's callback).
  void calc_generated_op(RunData& run, std::uint32_t op, double t, const double* x, double* vars) const;
  // Energy audit at (t, x): stored energy in all C and I (from the laws), and the balance residual
  // stored(t) - stored(0) - supplied(t) + dissipated(t), where supplied/dissipated are the audit
  // quadratures in x. Requires the audit.
  struct EnergyAudit {
    double stored = 0, supplied = 0, dissipated = 0, residual = 0;
  };
  EnergyAudit calc_energy_audit(const RunData& run, double t, const double* x) const;
  double calc_stored_energy(const RunData& run, double t, const double* x) const;

  // Internal program representation (public so the printer and tests in graph/ can read it).
  enum class OpKind : std::uint8_t { Source, Law1, LawN, Sum, Scale, ModScale, ModDivide, LinearBlock };
  struct Op {
    OpKind kind = OpKind::Sum;
    std::uint32_t out = 0;         // slot written (Source, Law1, Sum, Scale, Mod*)
    std::uint32_t in = 0;          // slot read (Law1, Scale, Mod*)
    double in_sign = 1.0;          // Law1: law(in_sign * v[in])
    double coef = 1.0;             // Law1/Source: output sign; Scale: factor; Mod*: sign
    const Law* law = nullptr;      // Source, Law1, LawN, Mod* (the ratio law)
    std::uint32_t arg_begin = 0;   // Sum: terms; LawN: inputs then outputs; LinearBlock: outs, ins, matrix
    std::uint32_t arg_count = 0;   // Sum: #terms; LawN: #ports; LinearBlock: #outs
    std::uint32_t arg_count2 = 0;  // LinearBlock: #ins
    std::uint32_t element = 0;     // the element this op belongs to (printouts, diagnostics)
  };
  // A row of the lowered program (see below):
  // out = sum_{k in [begin, mid)} coef[k] * x[idx[k]] + sum_{k in [mid, end)} coef[k] * vars[idx[k]].
  struct LowRow {
    std::uint32_t target, begin, mid, end;
  };
  struct XdotBlock {
    std::uint32_t width = 0;
    bool from_v = false, add = false;
    bool contiguous = false;  // rows write target[0], target[0] + 1, ... (target holds one entry)
    std::size_t rows = 0;
    std::vector<std::uint32_t> target, idx, ptr;
    std::vector<double> coef;
  };

 private:
  friend class ModelLayout;
  friend class ModelCompiler;
  friend class ProgramLowering;
  friend class RunData;
  CompiledProgram() = default;
  void run_all_ops(RunData& run, double t, const double* x) const;
  // The lowered program (derivatives(), event_functions()): only what x' and the event laws need.
  // Fills the inputs of every nonlinear op (and the audit slots) in run.vars, and x' if xdot is given.
  void run_lowered(RunData& run, double t, const double* x, double* xdot) const;
  // The probe program: fills in run.vars the slots the probes read (probe_reads_).
  void run_probe_program(RunData& run, double t, const double* x) const;

  ModelTopology topology_;
  CausalAssignment causality_;
  std::vector<StateInfo> states_;
  std::vector<std::int64_t> first_state_;  // per element: index of its first state, -1 if none
  std::size_t n_states_ = 0;
  bool audit_ = true;
  bool linear_ = true;
  std::vector<double> x0_;

  // Slots: [0, n_states) mirror x; then one per distinct bond variable after aliasing.
  std::vector<std::uint32_t> effort_slot_, flow_slot_;  // per bond
  std::vector<std::string> slot_names_;
  std::vector<Op> ops_;
  std::vector<std::uint32_t> arg_slots_;
  std::vector<double> arg_coefs_;
  std::vector<double> block_matrix_;  // LinearBlock matrices, row-major
  double compile_cpu_seconds_ = 0.0;
  std::size_t law_scratch_size_ = 0;   // largest LawN: size of RunData's law_in/law_out
  std::vector<std::string> op_notes_;  // per op, for printouts
  std::vector<std::string> alias_notes_;

  // x'[i] = deriv_sign_[i] * vars[deriv_slot_[i]]
  std::vector<std::uint32_t> deriv_slot_;
  std::vector<double> deriv_sign_;
  // Energy audit: power terms sign * vars[e] * vars[f]
  struct PowerTerm {
    std::uint32_t e, f;
    double sign;
  };
  std::vector<PowerTerm> supplied_terms_, dissipated_terms_;
  double stored0_ = 0.0;
  // Events: laws with switching functions, and the op that feeds them.
  std::vector<std::uint32_t> event_ops_;
  std::size_t n_events_ = 0;
  // The op index and the law's own switch index of global event k (events are numbered law by law).
  std::pair<std::uint32_t, std::size_t> event_op(std::size_t k) const;

  std::vector<LawPtr> owned_laws_;  // laws the compiler made (conductance form of a linear R)
  std::vector<ProbeSpec> probes_;
  struct ProbeSlot {
    std::uint32_t a = 0, b = 0;
  };
  std::vector<ProbeSlot> probe_slots_;

  // ---- lowered run-time program (built by compiler/lowering.cc; ops_ stays for printouts) ----
  // Every linear op (Sum, Scale, linear laws, TF/GY, LinearBlock) is folded away at compile time: a
  // slot is a sparse linear combination of bases (states, outputs of nonlinear ops: sources, laws,
  // modulated ratios). Only slots a nonlinear op reads (and the audit terms) are materialised, each
  // by one row; x' is a sparse matrix-vector product over x and those bases.
  // Step: compute low_rows_[previous row_end, row_end), then run ops_[op] (a nonlinear op) if op != kNoOp.
  struct LowStep {
    std::uint32_t row_end, op;
  };
  static constexpr std::uint32_t kNoOp = 0xffffffffu;
  // What run_lowered and run_probe_program run: steps of rows into run.vars, each followed by its nonlinear op.
  void run_steps(RunData& run, double t, const double* x, const std::vector<LowStep>& steps,
                 const std::vector<LowRow>& rows, const std::vector<std::uint32_t>& idx,
                 const std::vector<double>& coef) const;
  std::vector<LowRow> low_rows_;  // rows into vars
  std::vector<LowStep> low_steps_;
  std::vector<std::uint32_t> low_idx_;
  std::vector<double> low_coef_;
  // x' as blocks of rows: each row is x'[target] (=|+=) sum coef * src[idx], src = x or vars. Width 1..4:
  // fixed-width rows (row r: idx/coef[r*W .. r*W+W)); width 0: CSR rows (ptr). Assigning blocks come
  // first, then the adding ones (the nonlinear parts of rows that also read x).
  std::vector<XdotBlock> xd_blocks_;

  // ---- probe program (built by compiler/lowering.cc) ----
  // The slots the probes read (Effort/Flow/Power slots, the slots custom outputs looked up) and, in
  // the steps/rows of the lowered program's form, what computes them: the lowered program's rows and
  // nonlinear ops they depend on, then rows for probe slots the lowered program never materialises.
  std::vector<std::uint32_t> probe_reads_;
  bool probes_read_all_slots_ = false;  // an output reads slots it did not look up: run_all_ops instead
  std::vector<LowRow> probe_rows_;
  std::vector<LowStep> probe_steps_;
  std::vector<std::uint32_t> probe_idx_;
  std::vector<double> probe_coef_;
};

// Everything one run of a CompiledProgram writes (MuJoCo's mjData): the variable slots, law and
// Jacobian scratch, per-run copies of laws that keep evaluation state (muParser expressions), the
// state of stateful outputs, and the generated RHS this run calls. Never shared between threads.
class RunData {
 public:
  explicit RunData(const CompiledProgram& program);
  RunData(const RunData&) = delete;
  RunData& operator=(const RunData&) = delete;

  std::vector<double> vars;                   // one per slot
  std::vector<double> law_in, law_out;        // LawN inputs/outputs
  std::vector<double> jac_f0, jac_f1, jac_x;  // analytic_jacobian
  std::vector<const Law*> op_law;             // per op: the law this run evaluates (shared or this run's copy)
  std::vector<std::unique_ptr<OutputState>> output_state;  // per probe (null for stateless outputs)
  // The run's own law for a law of the program (itself unless the law keeps evaluation state).
  const Law* law_for(const Law* shared) const;

  // The accepted past of the states when a law reads delayed states (Law::history_span > 0), else null.
  std::unique_ptr<StateHistory> history;
  double delay_step_limit = 0;  // the shortest constant delay of the laws (0 = none)

  std::shared_ptr<const GeneratedRhs> generated;  // keeps the shared object loaded
  GeneratedRhsFn generated_fn = nullptr;
  std::vector<double> generated_coefs;  // the c[] the generated RHS reads (this program's values)
  void* generated_owner = nullptr;      // the CompiledModel handed to the generated op callback

 private:
  std::vector<std::pair<const Law*, LawPtr>> copies_;  // program law -> this run's copy
};

// One run of a compiled program: the OdeSystem the integrators see, over (const program, run data).
// Runs made from the same program share it and nothing else, so they may run on different threads.
class CompiledModel final : public OdeSystem {
 public:
  using EnergyAudit = CompiledProgram::EnergyAudit;
  using LoweredStats = CompiledProgram::LoweredStats;
  using OpKind = CompiledProgram::OpKind;
  using Op = CompiledProgram::Op;

  // Compiles the graph (CompiledProgram::compile) and makes one run of it.
  static std::unique_ptr<CompiledModel> compile(BondGraph graph, std::vector<ProbeSpec> probes = {},
                                                const CompileOptions& options = {});
  // A new run of an already compiled program (fresh run data, same program).
  explicit CompiledModel(std::shared_ptr<const CompiledProgram> program);

  const CompiledProgram& get_program() const { return *program_; }
  const std::shared_ptr<const CompiledProgram>& program() const { return program_; }
  RunData& upd_run_data() { return run_; }

  // OdeSystem
  std::size_t state_size() const override { return program_->state_size(); }
  void initial_state(double* x) const override { program_->initial_state(x); }
  void derivatives(double t, const double* x, double* xdot) override { program_->calc_derivatives(run_, t, x, xdot); }
  std::size_t event_count() const override { return program_->event_count(); }
  void event_functions(double t, const double* x, double* g) override { program_->calc_event_functions(run_, t, x, g); }
  bool event_forceable(std::size_t k) const override { return program_->event_forceable(k); }
  void force_event_side(std::size_t k, int side) override { program_->force_event_side(run_, k, side); }
  std::string event_name(std::size_t k) const override { return program_->event_name(k); }
  std::string state_name(std::size_t i) const override { return program_->state_name(i); }
  bool is_quadrature_state(std::size_t i) const override { return i >= program_->physical_state_count(); }
  bool analytic_jacobian(double t, const double* x, double* J) override {
    return program_->calc_analytic_jacobian(run_, t, x, J);
  }
  bool keeps_history() const override { return run_.history != nullptr; }
  void accepted_step(double t, const double* x, const double* xdot) override { run_.history->record(t, x, xdot); }
  double max_step_limit() const override { return run_.delay_step_limit; }

  std::size_t physical_state_count() const { return program_->physical_state_count(); }
  const std::vector<StateInfo>& states() const { return program_->states(); }
  const ModelTopology& topology() const { return program_->topology(); }
  const CausalAssignment& causality() const { return program_->causality(); }
  bool has_energy_audit() const { return program_->has_energy_audit(); }
  bool is_linear() const { return program_->is_linear(); }
  std::size_t op_count() const { return program_->op_count(); }
  LoweredStats lowered_stats() const { return program_->lowered_stats(); }
  std::size_t lowered_term_count() const { return lowered_stats().terms; }
  CompiledProgram::GeneratedCode generated_code(bool annotate = false) const {
    return program_->generated_code(annotate);
  }
  std::string equations_text() const { return program_->equations_text(); }
  std::size_t probe_count() const { return program_->probe_count(); }
  const ProbeSpec& probe(std::size_t k) const { return program_->probe(k); }

  // Generated code (compiler/codegen.h): derivatives() and event_functions() of this run call the loaded
  // RHS instead of the lowered program. The loaded object is shared between runs.
  void use_generated_rhs(std::shared_ptr<const GeneratedRhs> rhs, std::vector<double> coefficients);
  bool uses_generated_rhs() const { return run_.generated_fn != nullptr; }

  // One output sample: runs the probe program, lets stateful outputs observe, writes probe values.
  void sample_outputs(double t, const double* x, double* out) { program_->calc_outputs(run_, t, x, out); }
  const double* calc_slots(double t, const double* x) { return program_->calc_slots(run_, t, x); }
  EnergyAudit energy_audit(double t, const double* x) const { return program_->calc_energy_audit(run_, t, x); }
  double stored_energy(double t, const double* x) const { return program_->calc_stored_energy(run_, t, x); }

 private:
  std::shared_ptr<const CompiledProgram> program_;
  RunData run_;
};

}  // namespace drillbond
