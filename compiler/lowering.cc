// The last compile phase: lowering the ordered ops into the run-time program of derivatives()
// (CompiledProgram's low_rows_, low_steps_, xd_blocks_). Symbolic forward substitution over the
// ordered ops: each linearly computed slot gets its expression in bases (states: slot < n_states,
// read from x; nonlinear op outputs and materialised slots: read from the run's vars). Nonlinear ops
// read materialised slots; x' is a sparse product. Last, the probe program of calc_outputs(): the
// slice of that program the probes read.
#include "compiler/lowering.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace drillbond {

class ProgramLowering {
 public:
  using Op = CompiledProgram::Op;
  using OpKind = CompiledProgram::OpKind;
  explicit ProgramLowering(CompiledProgram& m) : m_(m) {}

  using Expr = std::vector<std::pair<std::uint32_t, double>>;
  enum : std::uint8_t { kUnset = 0, kBase = 1, kLinear = 2 };

  void lower() {
    const std::size_t ns = m_.n_states_, nslots = m_.slot_names_.size();
    const auto& ops = m_.ops_;
    state_.assign(nslots, kUnset);
    for (std::size_t s = 0; s < ns; ++s) state_[s] = kBase;
    expr_.assign(nslots, {});
    mat_.assign(nslots, 0);
    emitted_.assign(nslots, 0);
    acc_.assign(nslots, 0.0);
    in_acc_.assign(nslots, 0);
    // Linear readers per slot (materialise a big expression read more than once, against fill-in).
    std::vector<std::uint32_t> readers(nslots, 0);
    for (const auto& op : ops) {
      if (op.kind == OpKind::Sum)
        for (std::uint32_t k = 0; k < op.arg_count; ++k) ++readers[m_.arg_slots_[op.arg_begin + k]];
      else if (op.kind == OpKind::Scale) ++readers[op.in];
      else if (op.kind == OpKind::LinearBlock)
        for (std::uint32_t c = 0; c < op.arg_count2; ++c) ++readers[m_.arg_slots_[op.arg_begin + op.arg_count + c]];
    }
    auto use = [&](std::uint32_t s) {  // a linear op reads s
      if (state_[s] == kLinear && expr_[s].size() > kMaxShared && readers[s] > 1) make_materialised(s);
    };
    for (std::uint32_t k = 0; k < ops.size(); ++k) {
      const Op& op = ops[k];
      switch (op.kind) {
        case OpKind::Sum:
          for (std::uint32_t j = 0; j < op.arg_count; ++j) {
            const auto s = m_.arg_slots_[op.arg_begin + j];
            use(s);
            accumulate(s, m_.arg_coefs_[op.arg_begin + j]);
          }
          finish(op.out);
          break;
        case OpKind::Scale:
          use(op.in);
          accumulate(op.in, op.coef);
          finish(op.out);
          break;
        case OpKind::LinearBlock: {
          const std::uint32_t nv = op.arg_count, nu = op.arg_count2;
          const std::uint32_t* outs = m_.arg_slots_.data() + op.arg_begin;
          const std::uint32_t* ins = outs + nv;
          for (std::uint32_t c = 0; c < nu; ++c) use(ins[c]);
          for (std::uint32_t r = 0; r < nv; ++r) {
            for (std::uint32_t c = 0; c < nu; ++c) {
              const double mrc = m_.block_matrix_[op.in + r * nu + c];
              if (mrc != 0.0) accumulate(ins[c], mrc);
            }
            finish(outs[r]);
          }
          break;
        }
        case OpKind::Source:
          state_[op.out] = kBase;
          push_step(k);
          break;
        case OpKind::Law1:
        case OpKind::ModScale:
        case OpKind::ModDivide:
          need(op.in);
          state_[op.out] = kBase;
          push_step(k);
          break;
        case OpKind::LawN:
          for (std::uint32_t j = 0; j < op.arg_count; ++j) need(m_.arg_slots_[op.arg_begin + j]);
          for (std::uint32_t j = 0; j < op.arg_count; ++j)
            state_[m_.arg_slots_[op.arg_begin + op.arg_count + j]] = kBase;
          push_step(k);
          break;
      }
    }
    if (m_.audit_) {
      for (const auto& p : m_.supplied_terms_) {
        need(p.e);
        need(p.f);
      }
      for (const auto& p : m_.dissipated_terms_) {
        need(p.e);
        need(p.f);
      }
    }
    // x' rows.
    std::vector<Expr> xd(ns);
    for (std::size_t i = 0; i < ns; ++i) {
      accumulate(m_.deriv_slot_[i], m_.deriv_sign_[i]);
      xd[i] = take();
      for (const auto& [b, c] : xd[i])
        if (b >= ns && mat_[b]) emit(b);
    }
    push_step(CompiledProgram::kNoOp);
    // Blocks keyed by (width 0..4, from_v, add); width 0 = CSR for wider rows.
    std::vector<CompiledProgram::XdotBlock> blocks(20);
    auto block = [&](std::size_t w, bool from_v, bool add) -> CompiledProgram::XdotBlock& {
      auto& bl = blocks[(add ? 10 : 0) + (from_v ? 5 : 0) + (w <= 4 ? w : 0)];
      bl.width = static_cast<std::uint32_t>(w <= 4 ? w : 0);
      bl.from_v = from_v;
      bl.add = add;
      if (bl.ptr.empty()) bl.ptr.push_back(0);
      return bl;
    };
    auto put = [&](std::uint32_t target, const Expr::const_iterator b, const Expr::const_iterator e, bool from_v,
                   bool add) {
      const auto w = static_cast<std::size_t>(e - b);
      auto& bl = block(w, from_v, add);
      bl.target.push_back(target);
      for (auto it = b; it != e; ++it) {
        bl.idx.push_back(it->first);
        bl.coef.push_back(it->second);
      }
      bl.ptr.push_back(static_cast<std::uint32_t>(bl.idx.size()));
    };
    for (std::size_t i = 0; i < ns; ++i) {
      Expr& e = xd[i];
      const auto mid = std::stable_partition(e.begin(), e.end(), [&](const auto& t) { return t.first < ns; });
      const auto t = static_cast<std::uint32_t>(i);
      if (mid != e.begin()) {
        put(t, e.begin(), mid, false, false);
        if (mid != e.end()) put(t, mid, e.end(), true, true);
      } else {
        put(t, e.begin(), e.end(), true, false);  // no x terms (or none at all: width 0, x' = 0)
      }
    }
    for (auto& bl : blocks) {
      if (bl.target.empty()) continue;
      bl.rows = bl.target.size();
      if (!bl.width) {
        m_.xd_blocks_.push_back(std::move(bl));
        continue;
      }
      // Split fixed-width blocks: long runs of consecutive targets need no target array.
      const std::size_t W = bl.width;
      CompiledProgram::XdotBlock rest;
      rest.width = bl.width;
      rest.from_v = bl.from_v;
      rest.add = bl.add;
      for (std::size_t r = 0; r < bl.rows;) {
        std::size_t e = r + 1;
        while (e < bl.rows && bl.target[e] == bl.target[e - 1] + 1) ++e;
        CompiledProgram::XdotBlock& dst = e - r >= kMinRun ? m_.xd_blocks_.emplace_back() : rest;
        if (e - r >= kMinRun) {
          dst.width = bl.width;
          dst.from_v = bl.from_v;
          dst.add = bl.add;
          dst.contiguous = true;
          dst.target.push_back(bl.target[r]);
        } else {
          dst.target.insert(dst.target.end(), bl.target.begin() + static_cast<std::ptrdiff_t>(r),
                            bl.target.begin() + static_cast<std::ptrdiff_t>(e));
        }
        dst.rows += e - r;
        dst.idx.insert(dst.idx.end(), bl.idx.begin() + static_cast<std::ptrdiff_t>(r * W),
                       bl.idx.begin() + static_cast<std::ptrdiff_t>(e * W));
        dst.coef.insert(dst.coef.end(), bl.coef.begin() + static_cast<std::ptrdiff_t>(r * W),
                        bl.coef.begin() + static_cast<std::ptrdiff_t>(e * W));
        r = e;
      }
      if (rest.rows) m_.xd_blocks_.push_back(std::move(rest));
    }
    // Assigning blocks before adding ones.
    std::stable_partition(m_.xd_blocks_.begin(), m_.xd_blocks_.end(), [](const auto& b) { return !b.add; });
    if (!m_.probes_read_all_slots_) slice_for_probes();
    std::vector<Expr>().swap(expr_);
  }

 private:
  static constexpr std::size_t kMaxShared = 8;
  static constexpr std::size_t kMinRun = 8;

  void accumulate(std::uint32_t s, double c) {
    auto add = [&](std::uint32_t b, double cb) {
      if (!in_acc_[b]) {
        in_acc_[b] = 1;
        touched_.push_back(b);
      }
      acc_[b] += cb;
    };
    if (state_[s] == kBase) add(s, c);
    else if (state_[s] == kLinear)
      for (const auto& [b, cb] : expr_[s]) add(b, c * cb);
    else throw ModelError({}, "internal: variable " + m_.slot_names_[s] + " is read before it is computed");
  }
  Expr take() {
    Expr e;
    e.reserve(touched_.size());
    for (auto b : touched_) {
      if (acc_[b] != 0.0) e.emplace_back(b, acc_[b]);
      acc_[b] = 0.0;
      in_acc_[b] = 0;
    }
    touched_.clear();
    return e;
  }
  void finish(std::uint32_t out) {
    expr_[out] = take();
    state_[out] = kLinear;
  }
  void make_materialised(std::uint32_t s) {
    mat_[s] = 1;
    state_[s] = kBase;  // readers from now on read vars_[s]; expr_[s] keeps its row
  }
  // s must be valid in vars_ before the next nonlinear op.
  void need(std::uint32_t s) {
    if (state_[s] == kLinear) make_materialised(s);
    if (s < m_.n_states_ && !emitted_[s]) {  // a state read by a law through vars_: copy it
      emitted_[s] = 1;
      m_.low_rows_.push_back(make_row(s, Expr{{s, 1.0}}));
    } else if (mat_[s]) {
      emit(s);
    }
  }
  void emit(std::uint32_t s) {
    if (emitted_[s]) return;
    emitted_[s] = 1;
    Expr& e = expr_[s];
    for (const auto& [b, c] : e)
      if (b >= m_.n_states_ && mat_[b]) emit(b);
    std::stable_partition(e.begin(), e.end(), [&](const auto& t) { return t.first < m_.n_states_; });
    m_.low_rows_.push_back(make_row(s, e));
  }
  CompiledProgram::LowRow make_row(std::uint32_t target, const Expr& e) {
    CompiledProgram::LowRow r;
    r.target = target;
    r.begin = static_cast<std::uint32_t>(m_.low_idx_.size());
    r.mid = r.begin;
    for (const auto& [b, c] : e) {
      m_.low_idx_.push_back(b);
      m_.low_coef_.push_back(c);
      if (b < m_.n_states_) ++r.mid;
    }
    r.end = static_cast<std::uint32_t>(m_.low_idx_.size());
    return r;
  }
  void push_step(std::uint32_t op) { m_.low_steps_.push_back({static_cast<std::uint32_t>(m_.low_rows_.size()), op}); }

  // The probe program: the dependency closure of the probe slots in the lowered program. A probe slot
  // is a state (copied from x), a nonlinear op's output, or a linear combination of such bases and
  // materialised slots; walking the lowered program backwards keeps the rows and ops that compute a
  // needed slot and marks what they read. Probe slots (and materialised slots only they read) that the
  // lowered program never computes get rows of their own at the end.
  void slice_for_probes() {
    const std::size_t ns = m_.n_states_, nslots = m_.slot_names_.size();
    std::vector<std::uint8_t> needed(nslots, 0), done(nslots, 0);
    // Rows after the lowered program's part: target = sum over the states (from x), then the rest.
    std::vector<CompiledProgram::LowRow> tail;
    std::vector<std::uint32_t> tail_idx;
    std::vector<double> tail_coef;
    auto append_tail = [&](const Expr& e, std::uint32_t target) {
      CompiledProgram::LowRow r{target, static_cast<std::uint32_t>(tail_idx.size()), 0, 0};
      for (const bool from_x : {true, false})
        for (const auto& [b, c] : e)
          if ((b < ns) == from_x) {
            tail_idx.push_back(b);
            tail_coef.push_back(c);
          }
      r.mid = r.begin;
      while (r.mid < tail_idx.size() && tail_idx[r.mid] < ns) ++r.mid;
      r.end = static_cast<std::uint32_t>(tail_idx.size());
      tail.push_back(r);
    };
    // A slot the probes read, after the lowered program: recursion depth is bounded by the chain of
    // materialised slots (each row's bases were computed before it).
    auto require = [&](auto&& self, std::uint32_t s) -> void {
      if (done[s]) return;
      done[s] = 1;
      if (s < ns) {
        append_tail(Expr{{s, 1.0}}, s);
      } else if (state_[s] == kBase && (!mat_[s] || emitted_[s])) {
        needed[s] = 1;  // an op output, or a materialised slot the lowered program computes
      } else if (state_[s] != kUnset) {
        for (const auto& [b, c] : expr_[s])
          if (b >= ns) self(self, b);
        append_tail(expr_[s], s);
      }
    };
    for (const auto s : m_.probe_reads_) require(require, s);
    // Backwards over the lowered program: a step is rows [previous row_end, row_end) then its op.
    const auto& steps = m_.low_steps_;
    const auto& rows = m_.low_rows_;
    std::vector<std::uint8_t> keep_op(steps.size(), 0), keep_row(rows.size(), 0);
    for (std::size_t i = steps.size(); i-- > 0;) {
      const std::uint32_t op = steps[i].op;
      if (op != CompiledProgram::kNoOp && writes_needed(m_.ops_[op], needed)) {
        keep_op[i] = 1;
        mark_inputs(m_.ops_[op], needed);
      }
      const std::uint32_t row_begin = i ? steps[i - 1].row_end : 0;
      for (std::uint32_t r = steps[i].row_end; r-- > row_begin;) {
        if (!needed[rows[r].target]) continue;
        keep_row[r] = 1;
        for (std::uint32_t k = rows[r].mid; k < rows[r].end; ++k) needed[m_.low_idx_[k]] = 1;
      }
    }
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::uint32_t row_begin = i ? steps[i - 1].row_end : 0;
      for (std::uint32_t r = row_begin; r < steps[i].row_end; ++r) {
        if (!keep_row[r]) continue;
        CompiledProgram::LowRow row = rows[r];
        const auto shift = static_cast<std::int64_t>(m_.probe_idx_.size()) - row.begin;
        m_.probe_idx_.insert(m_.probe_idx_.end(), m_.low_idx_.begin() + row.begin, m_.low_idx_.begin() + row.end);
        m_.probe_coef_.insert(m_.probe_coef_.end(), m_.low_coef_.begin() + row.begin, m_.low_coef_.begin() + row.end);
        row.begin = static_cast<std::uint32_t>(row.begin + shift);
        row.mid = static_cast<std::uint32_t>(row.mid + shift);
        row.end = static_cast<std::uint32_t>(row.end + shift);
        m_.probe_rows_.push_back(row);
      }
      if (keep_op[i]) m_.probe_steps_.push_back({static_cast<std::uint32_t>(m_.probe_rows_.size()), steps[i].op});
    }
    const auto offset = static_cast<std::uint32_t>(m_.probe_idx_.size());
    for (auto r : tail) {
      r.begin += offset;
      r.mid += offset;
      r.end += offset;
      m_.probe_rows_.push_back(r);
    }
    m_.probe_idx_.insert(m_.probe_idx_.end(), tail_idx.begin(), tail_idx.end());
    m_.probe_coef_.insert(m_.probe_coef_.end(), tail_coef.begin(), tail_coef.end());
    m_.probe_steps_.push_back({static_cast<std::uint32_t>(m_.probe_rows_.size()), CompiledProgram::kNoOp});
  }
  // Whether a nonlinear op writes a needed slot, and marking the slots it reads.
  bool writes_needed(const Op& op, const std::vector<std::uint8_t>& needed) const {
    if (op.kind != OpKind::LawN) return needed[op.out];
    for (std::uint32_t j = 0; j < op.arg_count; ++j)
      if (needed[m_.arg_slots_[op.arg_begin + op.arg_count + j]]) return true;
    return false;
  }
  void mark_inputs(const Op& op, std::vector<std::uint8_t>& needed) const {
    if (op.kind == OpKind::LawN) {
      for (std::uint32_t j = 0; j < op.arg_count; ++j) needed[m_.arg_slots_[op.arg_begin + j]] = 1;
    } else if (op.kind != OpKind::Source) {
      needed[op.in] = 1;
    }
  }

  std::vector<std::uint8_t> state_, mat_, emitted_, in_acc_;
  std::vector<Expr> expr_;
  std::vector<double> acc_;
  std::vector<std::uint32_t> touched_;

  CompiledProgram& m_;
};

void lower_program(CompiledProgram& program) { ProgramLowering(program).lower(); }

}  // namespace drillbond
