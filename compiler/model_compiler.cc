// compile(): bond graph -> ordered program. The phases are listed in CompiledProgram::compile; the
// last one, lowering, is its own unit (compiler/lowering.cc).
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>

#include <Eigen/Dense>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_map>

#include "compiler/compiled_model.h"
#include "compiler/lowering.h"
#include "numerics/cancellation.h"

namespace drillbond {

namespace {

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the lowest bond names the class
  }
};

std::string state_label(bool momentum, const std::string& id, bool field, std::size_t k) {
  std::ostringstream os;  // (not string concatenation: GCC 12 warns falsely on it here)
  os << (momentum ? "p_" : "q_") << id;
  if (field) os << "[" << k + 1 << "]";
  return os.str();
}

std::string quote(const Element& e) { return std::string(kind_name(e.kind)) + " '" + e.id + "'"; }

}  // namespace

class ModelCompiler {
 public:
  using Op = CompiledProgram::Op;
  using OpKind = CompiledProgram::OpKind;

  ModelCompiler(CompiledProgram& m, const BondGraph& graph, const CompileOptions& options)
      : m_(m), g_(graph), cache_(options.cache.get()) {
    m_.audit_ = options.energy_audit;
  }

  void run() {
    throw_if_cancelled("causal assignment");
    assign_or_reuse_causality();
    throw_if_cancelled("equation compilation");
    make_topology();
    make_states();
    make_slots();
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      if (e % 1024 == 0) throw_if_cancelled("equation compilation");
      emit(e);
    }
    throw_if_cancelled("equation ordering");
    order_ops();
    throw_if_cancelled("equation compilation");
    make_derivatives_and_audit();
    bind();
  }

 private:
  bool sets_effort(std::size_t e, std::size_t b) const { return m_.causality_.sets_effort(g_, e, b); }
  // +1 if bond b points into element e.
  double inward(std::size_t e, std::size_t b) const { return g_.bond(b).to == e ? 1.0 : -1.0; }
  std::uint32_t E(std::size_t b) const { return m_.effort_slot_[b]; }
  std::uint32_t F(std::size_t b) const { return m_.flow_slot_[b]; }

  // Everything SCAP (and its checks) reads: ids, kinds, which law forms exist, their port counts and
  // linearity, and the bonds. Equal keys give equal causal assignments.
  std::string structure_key() const {
    std::string key;
    key.reserve(32 * g_.element_count() + 16 * g_.bond_count());
    for (const auto& el : g_.elements()) {
      key += el.id;
      key += '|';
      key += std::to_string(static_cast<int>(el.kind));
      for (const Law* law : {el.law.get(), el.inverse.get()}) {
        if (!law) {
          key += ",-";
          continue;
        }
        key += ',' + std::to_string(law->inputs()) + ':' + std::to_string(law->outputs()) +
               (law->linear_gain() ? 'L' : 'N');
      }
      key += ';';
    }
    for (const auto& b : g_.bonds()) key += std::to_string(b.from) + '>' + std::to_string(b.to) + ';';
    return key;
  }

  void assign_or_reuse_causality() {
    if (!cache_) {
      m_.causality_ = assign_causality(g_);
      return;
    }
    const std::string key = structure_key();
    if (auto cached = cache_->find(key)) {
      m_.causality_ = *cached;
      return;
    }
    m_.causality_ = assign_causality(g_);
    cache_->store(key, std::make_shared<const CausalAssignment>(m_.causality_));
  }

  // What later stages need of the graph: names, kinds, origins, laws, bond ends.
  void make_topology() {
    auto& t = m_.topology_;
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      const auto& el = g_.element(e);
      t.elements_.push_back(ElementInfo{el.id, el.kind, el.where, el.origin, el.law, el.inverse});
      t.bonds_of_.push_back(g_.bonds_of(e));
      t.index_.emplace(el.id, e);
    }
    t.bonds_ = g_.bonds();
  }

  void make_states() {
    m_.first_state_.assign(g_.element_count(), -1);
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      const auto& el = g_.element(e);
      if (!is_storage(el.kind)) continue;
      m_.first_state_[e] = static_cast<std::int64_t>(m_.states_.size());
      const bool momentum = el.kind == ElementKind::I || el.kind == ElementKind::IField;
      const bool field = el.kind == ElementKind::CField || el.kind == ElementKind::IField;
      const std::size_t n = field ? m_.topology_.bonds_of(e).size() : 1;
      if (!el.initial_state.empty() && el.initial_state.size() != n)
        throw ModelError(el.where, quote(el) + " has " + std::to_string(el.initial_state.size()) +
                                       " initial values for " + std::to_string(n) + " states");
      for (std::size_t k = 0; k < n; ++k) {
        StateInfo s;
        s.element = e;
        s.port = k;
        s.momentum = momentum;
        s.name = state_label(momentum, el.id, field, k);
        m_.states_.push_back(s);
        m_.x0_.push_back(el.initial_state.empty() ? 0.0 : el.initial_state[k]);
        if (!std::isfinite(m_.x0_.back())) throw ModelError(el.where, quote(el) + " has a non-finite initial state");
      }
    }
    m_.n_states_ = m_.states_.size();
    if (m_.audit_) {
      m_.x0_.push_back(0.0);
      m_.x0_.push_back(0.0);
    }
  }

  void make_slots() {
    const std::size_t nb = g_.bond_count();
    UnionFind uf(2 * nb);  // 2b = effort of bond b, 2b+1 = flow
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      const auto kind = g_.element(e).kind;
      if (!is_junction(kind)) continue;
      const auto& bonds = m_.topology_.bonds_of(e);
      const std::size_t offset = kind == ElementKind::Zero ? 0 : 1;
      for (std::size_t k = 1; k < bonds.size(); ++k) uf.unite(2 * bonds[0] + offset, 2 * bonds[k] + offset);
    }
    std::unordered_map<std::size_t, std::uint32_t> slot_of_root;
    m_.slot_names_.clear();
    for (const auto& s : m_.states_) m_.slot_names_.push_back(s.name);
    m_.effort_slot_.resize(nb);
    m_.flow_slot_.resize(nb);
    for (std::size_t v = 0; v < 2 * nb; ++v) {
      const std::size_t root = uf.find(v);
      auto it = slot_of_root.find(root);
      if (it == slot_of_root.end()) {
        it = slot_of_root.emplace(root, static_cast<std::uint32_t>(m_.slot_names_.size())).first;
        m_.slot_names_.push_back(std::string(root % 2 == 0 ? "e" : "f") + std::to_string(root / 2 + 1));
      }
      (v % 2 == 0 ? m_.effort_slot_ : m_.flow_slot_)[v / 2] = it->second;
    }
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      const auto& el = g_.element(e);
      if (!is_junction(el.kind)) continue;
      const bool zero = el.kind == ElementKind::Zero;
      std::set<std::string> names;
      for (std::size_t b : m_.topology_.bonds_of(e))
        names.insert(std::string(zero ? "e" : "f") + std::to_string(b + 1));
      std::string note = zero ? "common effort of 0-junction '" : "common flow of 1-junction '";
      note += el.id + "': ";
      bool first = true;
      for (const auto& n : names) {
        note += (first ? "" : " = ") + n;
        first = false;
      }
      m_.alias_notes_.push_back(note);
    }
  }

  std::uint32_t state_slot(std::size_t e, std::size_t port) const {
    return static_cast<std::uint32_t>(m_.first_state_[e] + static_cast<std::int64_t>(port));
  }

  void push(Op op, std::vector<std::uint32_t> reads, std::vector<std::uint32_t> writes) {
    ops_.push_back(op);
    reads_.push_back(std::move(reads));
    writes_.push_back(std::move(writes));
  }

  void law1(std::size_t e, std::uint32_t out, double out_sign, const Law* law, std::uint32_t in, double in_sign) {
    Op op;
    if (law->linear_gain() && law->event_count() == 0 && !law->depends_on_state() && !law->depends_on_time()) {
      // A constant-gain law is one multiply: emit it as a Scale and keep the law for printouts.
      op.kind = OpKind::Scale;
      op.out = out;
      op.in = in;
      op.coef = out_sign * in_sign * *law->linear_gain();
      op.law = law;
      op.in_sign = in_sign;
      op.arg_count2 = out_sign < 0 ? 1u : 0u;
      op.element = static_cast<std::uint32_t>(e);
      push(op, {in}, {out});
      return;
    }
    op.kind = OpKind::Law1;
    op.out = out;
    op.coef = out_sign;
    op.law = law;
    op.in = in;
    op.in_sign = in_sign;
    op.element = static_cast<std::uint32_t>(e);
    push(op, {in}, {out});
  }

  void scale(std::size_t e, std::uint32_t out, std::uint32_t in, double c) {
    Op op;
    op.kind = OpKind::Scale;
    op.out = out;
    op.in = in;
    op.coef = c;
    op.element = static_cast<std::uint32_t>(e);
    push(op, {in}, {out});
  }

  void modulated(std::size_t e, OpKind kind, std::uint32_t out, std::uint32_t in, const Law* ratio) {
    Op op;
    op.kind = kind;
    op.out = out;
    op.in = in;
    op.law = ratio;
    op.element = static_cast<std::uint32_t>(e);
    push(op, {in}, {out});
  }

  void sum(std::size_t e, std::uint32_t out, const std::vector<std::pair<std::uint32_t, double>>& terms) {
    Op op;
    op.kind = OpKind::Sum;
    op.out = out;
    op.element = static_cast<std::uint32_t>(e);
    op.arg_begin = static_cast<std::uint32_t>(m_.arg_slots_.size());
    op.arg_count = static_cast<std::uint32_t>(terms.size());
    std::vector<std::uint32_t> reads;
    for (const auto& [slot, c] : terms) {
      m_.arg_slots_.push_back(slot);
      m_.arg_coefs_.push_back(c);
      reads.push_back(slot);
    }
    push(op, std::move(reads), {out});
  }

  double constant_ratio(const Element& el) const {
    if (el.law->depends_on_time() || el.law->depends_on_state() || el.law->inputs() != 0)
      throw ModelError(el.where, quote(el) + " has a ratio that varies; use MTF/MGY for a modulated ratio");
    double r = 0.0;
    el.law->evaluate(nullptr, &r, LawContext{0.0, m_.x0_.data()});
    if (!std::isfinite(r)) throw ModelError(el.where, quote(el) + " has a non-finite ratio");
    return r;
  }

  void emit(std::size_t e) {
    const auto& el = g_.element(e);
    const auto& bonds = m_.topology_.bonds_of(e);
    switch (el.kind) {
      case ElementKind::Se: {
        Op op;
        op.kind = OpKind::Source;
        op.out = E(bonds[0]);
        op.law = el.law.get();
        op.element = static_cast<std::uint32_t>(e);
        push(op, {}, {op.out});
        track_nonlinear(*el.law);
        break;
      }
      case ElementKind::Sf: {
        Op op;
        op.kind = OpKind::Source;
        op.out = F(bonds[0]);
        op.coef = -inward(e, bonds[0]);
        op.law = el.law.get();
        op.element = static_cast<std::uint32_t>(e);
        push(op, {}, {op.out});
        track_nonlinear(*el.law);
        break;
      }
      case ElementKind::C:
        law1(e, E(bonds[0]), 1.0, el.law.get(), state_slot(e, 0), 1.0);
        track_nonlinear(*el.law);
        break;
      case ElementKind::I: {
        const double s = inward(e, bonds[0]);
        law1(e, F(bonds[0]), s, el.law.get(), state_slot(e, 0), 1.0);
        track_nonlinear(*el.law);
        break;
      }
      case ElementKind::R: {
        const std::size_t b = bonds[0];
        const double s = inward(e, b);
        if (sets_effort(e, b)) {
          if (!el.law)
            throw ModelError(el.where, quote(el) +
                                           " must set an effort (resistance causality) but has only a conductance law "
                                           "f = g(e); give its resistance form as effort=\"...\" (a function of f)");
          law1(e, E(b), 1.0, el.law.get(), F(b), s);
          track_nonlinear(*el.law);
        } else {
          const Law* inv = el.inverse.get();
          if (!inv && !el.law->linear_gain())
            throw ModelError(el.where, quote(el) +
                                           " must set a flow (conductance causality) but has only a resistance law "
                                           "e = h(f); give its inverse as flow=\"...\" (a function of e)");
          if (!inv) {
            const double gain = *el.law->linear_gain();
            if (gain == 0.0)
              throw ModelError(el.where, quote(el) +
                                             " has zero resistance but must set a flow (conductance causality); "
                                             "a zero resistance is a short: remove the R");
            m_.owned_laws_.push_back(std::make_shared<LinearLaw>(1.0 / gain));
            inv = m_.owned_laws_.back().get();
          }
          law1(e, F(b), s, inv, E(b), 1.0);
          track_nonlinear(*inv);
        }
        break;
      }
      case ElementKind::CField:
      case ElementKind::IField:
      case ElementKind::RField: {
        const bool c = el.kind == ElementKind::CField, i = el.kind == ElementKind::IField;
        Op op;
        op.kind = OpKind::LawN;
        op.law = el.law.get();
        op.element = static_cast<std::uint32_t>(e);
        op.arg_begin = static_cast<std::uint32_t>(m_.arg_slots_.size());
        op.arg_count = static_cast<std::uint32_t>(bonds.size());
        std::vector<std::uint32_t> reads, writes;
        for (std::size_t k = 0; k < bonds.size(); ++k) {
          const std::uint32_t in = (c || i) ? state_slot(e, k) : F(bonds[k]);
          m_.arg_slots_.push_back(in);
          m_.arg_coefs_.push_back((c || i) ? 1.0 : inward(e, bonds[k]));
          reads.push_back(in);
        }
        for (std::size_t k = 0; k < bonds.size(); ++k) {
          const std::uint32_t out = i ? F(bonds[k]) : E(bonds[k]);
          m_.arg_slots_.push_back(out);
          m_.arg_coefs_.push_back(i ? inward(e, bonds[k]) : 1.0);
          writes.push_back(out);
        }
        push(op, std::move(reads), std::move(writes));
        linear_ = false;
        m_.law_scratch_size_ = std::max(m_.law_scratch_size_, bonds.size());
        break;
      }
      case ElementKind::Zero:
      case ElementKind::One: {
        const bool zero = el.kind == ElementKind::Zero;
        // The strong bond: the one that brings the effort (0) or flow (1) in.
        std::size_t strong = bonds[0];
        for (std::size_t b : bonds)
          if (sets_effort(e, b) != zero) strong = b;
        std::vector<std::pair<std::uint32_t, double>> terms;
        const double ks = inward(e, strong);
        for (std::size_t b : bonds)
          if (b != strong) terms.emplace_back(zero ? F(b) : E(b), -ks * inward(e, b));
        sum(e, zero ? F(strong) : E(strong), terms);
        break;
      }
      case ElementKind::TF:
      case ElementKind::GY:
      case ElementKind::MTF:
      case ElementKind::MGY: {
        const std::size_t b1 = g_.bond(bonds[0]).to == e ? bonds[0] : bonds[1];
        const std::size_t b2 = b1 == bonds[0] ? bonds[1] : bonds[0];
        const bool tf = el.kind == ElementKind::TF || el.kind == ElementKind::MTF;
        const bool modulated_ratio = el.kind == ElementKind::MTF || el.kind == ElementKind::MGY;
        const bool forward = sets_effort(e, b1);  // TF: e1 = r e2, f2 = r f1. GY: e1 = r f2, e2 = r f1.
        if (modulated_ratio) {
          linear_ = false;
          const Law* r = el.law.get();
          if (tf) {
            if (forward) {
              modulated(e, OpKind::ModScale, E(b1), E(b2), r);
              modulated(e, OpKind::ModScale, F(b2), F(b1), r);
            } else {
              modulated(e, OpKind::ModDivide, E(b2), E(b1), r);
              modulated(e, OpKind::ModDivide, F(b1), F(b2), r);
            }
          } else {
            if (forward) {
              modulated(e, OpKind::ModScale, E(b1), F(b2), r);
              modulated(e, OpKind::ModScale, E(b2), F(b1), r);
            } else {
              modulated(e, OpKind::ModDivide, F(b2), E(b1), r);
              modulated(e, OpKind::ModDivide, F(b1), E(b2), r);
            }
          }
          break;
        }
        const double r = constant_ratio(el);
        if (!forward && r == 0.0)
          throw ModelError(el.where, quote(el) +
                                         " has ratio 0 but its causality needs to divide by it; "
                                         "a zero ratio decouples the ports: remove the element");
        if (tf) {
          if (forward) {
            scale(e, E(b1), E(b2), r);
            scale(e, F(b2), F(b1), r);
          } else {
            scale(e, E(b2), E(b1), 1.0 / r);
            scale(e, F(b1), F(b2), 1.0 / r);
          }
        } else {
          if (forward) {
            scale(e, E(b1), F(b2), r);
            scale(e, E(b2), F(b1), r);
          } else {
            scale(e, F(b2), E(b1), 1.0 / r);
            scale(e, F(b1), E(b2), 1.0 / r);
          }
        }
        break;
      }
    }
  }

  void track_nonlinear(const Law& law) {
    if (law.inputs() == 0) return;  // sources are affine, whatever their time law
    if (!law.linear_gain() || law.depends_on_state() || law.depends_on_time()) linear_ = false;
  }

  // Linear coefficients of an op: out = sum c_k * v[slot_k].
  bool linear_terms(const Op& op, std::vector<std::pair<std::uint32_t, double>>& terms) const {
    terms.clear();
    switch (op.kind) {
      case OpKind::Sum:
        for (std::uint32_t k = 0; k < op.arg_count; ++k)
          terms.emplace_back(m_.arg_slots_[op.arg_begin + k], m_.arg_coefs_[op.arg_begin + k]);
        return true;
      case OpKind::Scale: terms.emplace_back(op.in, op.coef); return true;  // incl. linear laws
      case OpKind::Law1:
        if (!op.law->linear_gain() || op.law->depends_on_state() || op.law->depends_on_time()) return false;
        terms.emplace_back(op.in, op.coef * op.in_sign * *op.law->linear_gain());
        return true;
      default: return false;
    }
  }

  void order_ops() {
    const std::size_t n = ops_.size();
    std::vector<std::int64_t> writer(m_.slot_names_.size(), -1);
    for (std::size_t k = 0; k < n; ++k)
      for (auto s : writes_[k]) {
        if (writer[s] >= 0) {
          const auto& a = g_.element(ops_[static_cast<std::size_t>(writer[s])].element);
          const auto& b = g_.element(ops_[k].element);
          throw ModelError(b.where, "internal: variable " + m_.slot_names_[s] + " is computed by both " + quote(a) +
                                        " and " + quote(b) + " (please report this model)");
        }
        writer[s] = static_cast<std::int64_t>(k);
      }
    using Dep = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
    Dep dep(n);
    std::vector<bool> self_loop(n, false);
    for (std::size_t k = 0; k < n; ++k)
      for (auto s : reads_[k]) {
        if (s < m_.n_states_) continue;  // states are known at the start of every pass
        if (writer[s] < 0) throw ModelError({}, "internal: variable " + m_.slot_names_[s] + " is never computed");
        const auto w = static_cast<std::size_t>(writer[s]);
        if (w == k) self_loop[k] = true;
        boost::add_edge(w, k, dep);
      }
    std::vector<int> comp(n, 0);
    const int n_comp = n ? boost::strong_components(dep, boost::make_iterator_property_map(
                                                             comp.begin(), boost::get(boost::vertex_index, dep)))
                         : 0;
    std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(n_comp));
    for (std::size_t k = 0; k < n; ++k) members[static_cast<std::size_t>(comp[k])].push_back(k);
    Dep cond(static_cast<std::size_t>(n_comp));
    for (std::size_t k = 0; k < n; ++k)
      for (auto [it, end] = boost::out_edges(k, dep); it != end; ++it) {
        const auto t = boost::target(*it, dep);
        if (comp[k] != comp[t])
          boost::add_edge(static_cast<std::size_t>(comp[k]), static_cast<std::size_t>(comp[t]), cond);
      }
    std::vector<std::size_t> order;
    boost::topological_sort(cond, std::back_inserter(order));
    std::reverse(order.begin(), order.end());
    std::vector<Op> ordered;
    for (std::size_t c : order) {
      const auto& mem = members[c];
      if (mem.size() == 1 && !self_loop[mem[0]]) {
        ordered.push_back(ops_[mem[0]]);
        continue;
      }
      ordered.push_back(linear_block(mem));
    }
    m_.ops_ = std::move(ordered);
    for (std::size_t k = 0; k < m_.ops_.size(); ++k) {
      const auto& op = m_.ops_[k];
      // Sources switch too: a controller's torque limit, a user's (x >= 1 ? a : b).
      if ((op.kind == OpKind::Law1 || op.kind == OpKind::LawN || op.kind == OpKind::Source) &&
          op.law->event_count() > 0) {
        m_.event_ops_.push_back(static_cast<std::uint32_t>(k));
        m_.n_events_ += op.law->event_count();
      }
    }
  }

  // An algebraic loop: solve (I - A) v = B u once, at compile time, when every op in it is linear
  // with constant coefficients; emit v = M u.
  Op linear_block(const std::vector<std::size_t>& mem) {
    std::vector<std::uint32_t> outs;
    std::set<std::size_t> elems;
    for (std::size_t k : mem) {
      elems.insert(ops_[k].element);
      outs.push_back(ops_[k].out);
    }
    std::ostringstream loop;
    for (std::size_t e : elems) loop << (loop.tellp() > 0 ? ", " : "") << quote(g_.element(e));
    std::vector<std::uint32_t> ins;
    std::vector<std::pair<std::uint32_t, double>> terms;
    std::vector<std::vector<std::pair<std::uint32_t, double>>> all_terms;
    for (std::size_t k : mem) {
      if (!linear_terms(ops_[k], terms)) {
        const auto& el = g_.element(ops_[k].element);
        throw ModelError(el.where,
                         "nonlinear algebraic loop through " + loop.str() + ": the variables " + slot_list(outs) +
                             " depend on each other instantaneously and " + quote(el) +
                             " is nonlinear or modulated, so the loop cannot be solved once for all. Break the loop "
                             "with a small storage element (a C or I), or make the elements on it linear.");
      }
      all_terms.push_back(terms);
      for (const auto& [s, c] : terms)
        if (std::find(outs.begin(), outs.end(), s) == outs.end() && std::find(ins.begin(), ins.end(), s) == ins.end())
          ins.push_back(s);
    }
    const auto nv = static_cast<Eigen::Index>(outs.size()), nu = static_cast<Eigen::Index>(ins.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(nv, nv), B = Eigen::MatrixXd::Zero(nv, nu);
    for (Eigen::Index r = 0; r < nv; ++r)
      for (const auto& [s, c] : all_terms[static_cast<std::size_t>(r)]) {
        auto it = std::find(outs.begin(), outs.end(), s);
        if (it != outs.end()) A(r, it - outs.begin()) -= c;
        else B(r, std::find(ins.begin(), ins.end(), s) - ins.begin()) += c;
      }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    lu.setThreshold(1e-12);
    if (!lu.isInvertible())
      throw ModelError(
          g_.element(*elems.begin()).where,
          "singular algebraic loop through " + loop.str() + ": the loop equations for " + slot_list(outs) +
              " have no unique solution (for example resistances that cancel). Check the signs and values.");
    const Eigen::MatrixXd M = lu.solve(B);
    Op op;
    op.kind = OpKind::LinearBlock;
    op.element = static_cast<std::uint32_t>(*elems.begin());
    op.arg_begin = static_cast<std::uint32_t>(m_.arg_slots_.size());
    op.arg_count = static_cast<std::uint32_t>(nv);
    op.arg_count2 = static_cast<std::uint32_t>(nu);
    for (auto s : outs) {
      m_.arg_slots_.push_back(s);
      m_.arg_coefs_.push_back(0.0);
    }
    for (auto s : ins) {
      m_.arg_slots_.push_back(s);
      m_.arg_coefs_.push_back(0.0);
    }
    op.in = static_cast<std::uint32_t>(m_.block_matrix_.size());
    for (Eigen::Index r = 0; r < nv; ++r)
      for (Eigen::Index c = 0; c < nu; ++c) m_.block_matrix_.push_back(M(r, c));
    std::string note = "algebraic loop through " + loop.str() + " solved as a linear system";
    m_.op_notes_.resize(m_.ops_.size());
    block_notes_.push_back(note);
    return op;
  }

  std::string slot_list(const std::vector<std::uint32_t>& slots) const {
    std::string s;
    for (auto k : slots) s += (s.empty() ? "" : ", ") + m_.slot_names_[k];
    return s;
  }

  void make_derivatives_and_audit() {
    for (const auto& st : m_.states_) {
      const auto& el = g_.element(st.element);
      const std::size_t b = m_.topology_.bonds_of(st.element)[st.port];
      if (st.momentum) {
        m_.deriv_slot_.push_back(E(b));
        m_.deriv_sign_.push_back(1.0);
      } else {
        m_.deriv_slot_.push_back(F(b));
        m_.deriv_sign_.push_back(inward(st.element, b));
      }
      (void)el;
    }
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      const auto kind = g_.element(e).kind;
      for (std::size_t b : m_.topology_.bonds_of(e)) {
        if (kind == ElementKind::Se || kind == ElementKind::Sf)
          m_.supplied_terms_.push_back({E(b), F(b), -inward(e, b)});
        else if (kind == ElementKind::R || kind == ElementKind::RField)
          m_.dissipated_terms_.push_back({E(b), F(b), inward(e, b)});
      }
    }
  }

  void bind() {
    struct Resolver final : StateResolver {
      const CompiledProgram& m;
      std::unordered_map<std::string, std::size_t> index;
      explicit Resolver(const CompiledProgram& model) : m(model) {
        const auto names = state_names();
        for (std::size_t i = 0; i < names.size(); ++i) index.emplace(names[i], i);
      }
      std::optional<std::size_t> find_state(const std::string& name) const override {
        auto it = index.find(name);
        if (it == index.end()) return std::nullopt;
        return it->second;
      }
      std::vector<std::string> state_names() const override {
        std::vector<std::string> out;
        for (const auto& st : m.states_) {
          const auto& el = m.topology_.element(st.element);
          const bool field = el.kind == ElementKind::CField || el.kind == ElementKind::IField;
          out.push_back(el.id + (field ? ".state" + std::to_string(st.port + 1) : ".state"));
        }
        return out;
      }
    } resolver(m_);
    // Laws that read states are bound as copies the program owns (the topology's and the ops' laws
    // are replaced): the graph's laws stay as they were, so one graph compiles into independent programs.
    std::unordered_map<const Law*, LawPtr> bound;
    for (std::size_t e = 0; e < g_.element_count(); ++e) {
      auto& el = m_.topology_.elements_[e];
      for (LawPtr* law : {&el.law, &el.inverse}) {
        if (!*law) continue;
        auto it = bound.find(law->get());
        if (it == bound.end()) {
          LawPtr copy;
          try {
            copy = (*law)->bind(resolver);
          } catch (const std::invalid_argument& ex) {
            throw ModelError(el.where, quote(g_.element(e)) + ": " + ex.what());
          }
          it = bound.emplace(law->get(), std::move(copy)).first;
        }
        if (it->second) *law = it->second;
        // A state-reading law with switches (a clamped controller source) is piecewise linear at best.
        if ((*law)->depends_on_state() && ((*law)->inputs() > 0 || (*law)->event_count() > 0)) linear_ = false;
      }
    }
    for (auto& op : m_.ops_)
      if (op.law)
        if (const auto it = bound.find(op.law); it != bound.end() && it->second) op.law = it->second.get();
    m_.linear_ = linear_;
    // Op notes for printouts.
    m_.op_notes_.assign(m_.ops_.size(), "");
    std::size_t block = 0;
    for (std::size_t k = 0; k < m_.ops_.size(); ++k)
      if (m_.ops_[k].kind == OpKind::LinearBlock) m_.op_notes_[k] = block_notes_[block++];
  }

  CompiledProgram& m_;
  const BondGraph& g_;
  CompileCache* cache_ = nullptr;
  std::vector<Op> ops_;
  std::vector<std::vector<std::uint32_t>> reads_, writes_;
  std::vector<std::string> block_notes_;
  bool linear_ = true;
};

std::shared_ptr<const CompiledProgram> CompiledProgram::compile(BondGraph graph, std::vector<ProbeSpec> probes,
                                                                const CompileOptions& options) {
  const auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double cpu0 = cpu_now();
  std::shared_ptr<CompiledProgram> m(new CompiledProgram());
  ModelCompiler(*m, graph, options).run();
  // Probes: resolve what each reads (the custom outputs' slots: those they look up in bind()).
  std::vector<std::uint32_t>& reads = m->probe_reads_;
  const ModelLayout layout(*m, reads);
  for (auto& p : probes) {
    ProbeSlot slot;
    try {
      if (p.quantity == ProbeQuantity::Custom) {
        if (!p.custom) throw std::invalid_argument("custom probe without an output function");
        p.custom->bind(layout);
        if (!p.custom->reads_only_looked_up_slots()) m->probes_read_all_slots_ = true;
      } else {
        const auto e = layout.element(p.element);
        if (!e) throw std::invalid_argument("unknown element '" + p.element + "'");
        const auto& el = m->topology_.element(*e);
        const auto kind = el.kind;
        const bool one_port = !is_junction(kind) && !is_two_port(kind) && m->topology_.bonds_of(*e).size() == 1;
        switch (p.quantity) {
          case ProbeQuantity::State: slot.a = static_cast<std::uint32_t>(layout.state_index(p.element)); break;
          case ProbeQuantity::Effort:
            if (!one_port && kind != ElementKind::Zero)
              throw std::invalid_argument("effort of " + std::string(kind_name(kind)) + " '" + p.element +
                                          "' is ambiguous; probe a one-port element or a 0-junction");
            slot.a = m->effort_slot_[m->topology_.bonds_of(*e)[0]];
            break;
          case ProbeQuantity::Flow:
            if (!one_port && kind != ElementKind::One)
              throw std::invalid_argument("flow of " + std::string(kind_name(kind)) + " '" + p.element +
                                          "' is ambiguous; probe a one-port element or a 1-junction");
            slot.a = m->flow_slot_[m->topology_.bonds_of(*e)[0]];  // positive in the bond's direction
            break;
          case ProbeQuantity::Power:
            if (!one_port)
              throw std::invalid_argument("power needs a one-port element; '" + p.element + "' is a " +
                                          kind_name(kind));
            slot.a = m->effort_slot_[m->topology_.bonds_of(*e)[0]];
            slot.b = m->flow_slot_[m->topology_.bonds_of(*e)[0]];  // e*f, positive along the half-arrow
            break;
          case ProbeQuantity::Custom: break;
        }
      }
    } catch (const std::invalid_argument& ex) {
      throw ModelError(p.where, "probe '" + p.name + "': " + ex.what());
    }
    if (p.quantity == ProbeQuantity::Effort || p.quantity == ProbeQuantity::Flow) reads.push_back(slot.a);
    if (p.quantity == ProbeQuantity::Power) reads.insert(reads.end(), {slot.a, slot.b});
    m->probe_slots_.push_back(slot);
  }
  m->probes_ = std::move(probes);
  std::sort(reads.begin(), reads.end());
  reads.erase(std::unique(reads.begin(), reads.end()), reads.end());
  // Lowered last: the probe program is the slice of the lowered program that the probes read.
  throw_if_cancelled("equation lowering");
  lower_program(*m);
  m->stored0_ = m->calc_stored_energy(RunData(*m), 0.0, m->x0_.data());
  m->compile_cpu_seconds_ = cpu_now() - cpu0;
  return m;
}

}  // namespace drillbond
