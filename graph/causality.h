#pragma once
// Sequential causality assignment (SCAP), in 20-sim's order: fixed (sources, fields, one-form
// nonlinear R) -> constraint propagation through junctions, TF and GY -> preferred (integral
// causality of storage) -> indifferent (linear R) -> any bond still open (zero-order loops).
// Conflicts and derivative causality are reported as ModelError naming elements and bonds.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "graph/bond_graph.h"

namespace drillbond {

enum class EffortSide : std::int8_t { Unassigned, From, To };  // which end of a bond sets the effort

struct CausalAssignment {
  std::vector<EffortSide> effort_setter;  // per bond
  // How each bond got its causality (for printouts and loop diagnostics).
  enum class Stage : std::int8_t { Fixed, Propagated, Preferred, Indifferent, Arbitrary };
  std::vector<Stage> stage;
  std::size_t arbitrary_choices = 0;  // > 0 means zero-order causal paths (algebraic loops likely)

  // True if element `e` sets the effort on bond `b` (e is an end of b).
  bool sets_effort(const BondGraph& g, std::size_t e, std::size_t b) const {
    const auto s = effort_setter[b];
    return (s == EffortSide::From && g.bond(b).from == e) || (s == EffortSide::To && g.bond(b).to == e);
  }
};

// Runs SCAP. Throws ModelError for: elements with the wrong number of bonds, causal conflicts,
// storage forced into derivative causality (with the chain that forces it and how to remodel).
CausalAssignment assign_causality(const BondGraph& graph);

// Port checks shared by causality and compile: one-ports have one bond, TF/GY one in and one out.
void check_ports(const BondGraph& graph);

}  // namespace drillbond
