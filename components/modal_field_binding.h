#pragma once
// The multiport fields of a modal beam in one or two lateral planes, shared by Bha and MultiSpanBha:
// the stiffness C-field over all modal displacements (when drive torque or axial DOFs couple the modes)
// with the torque's end-slope Se sources, and the mud-drag R-field over all modal velocities.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "components/component.h"

namespace drillbond::components {

// Element ids of a modal beam `owner` (plane 0 = x, 1 = y; n from 1), the same for both components.
std::string modal_junction_id(const std::string& owner, std::size_t plane, std::size_t n);       // "<owner>.x.mode<n>"
std::string modal_torque_source_id(const std::string& owner, std::size_t plane, std::size_t n);  // "<junction>.torque"
std::string modal_stiffness_field_id(const std::string& owner);  // "<owner>.modes.stiffness", ports x1..xN, y1..yN
std::string modal_mud_drag_id(const std::string& owner);         // "<owner>.mud_drag"

// Whose mode junctions the fields bond to and how many.
struct ModalJunctions {
  std::string owner;
  SourceLocation where;
  std::size_t planes = 1, modes = 0;
};

// The modal stiffness of the planes as one matrix over (x modes, y modes): diag(k_n) per plane, plus
// `geometric` (modes x modes, the axial prestress's share; empty: none) on each plane's block, plus
// the drive torque's conservative part `torque_conservative` W as the x-y blocks [[., W], [-W, .]]
// (empty: none).
struct ModalStiffness {
  const std::vector<double>& diagonal;
  const Eigen::MatrixXd& geometric;
  const Eigen::MatrixXd& torque_conservative;
  const Eigen::MatrixXd& torque_end;         // S_m for add_torque_end_sources (empty: no sources)
  std::vector<double> initial_displacement;  // plane-major, one per field port
};

// Adds the C-field modal_stiffness_field_id with law K (ModalStiffness) bonded to every mode junction,
// and the torque's end-slope sources on the junctions.
void bind_modal_stiffness_field(BondGraph& g, const ModalJunctions& modes, const ModalStiffness& stiffness);
// Adds the R-field modal_mud_drag_id with `law` bonded to every mode junction; nothing when `law` is null.
void bind_mud_drag_field(BondGraph& g, const ModalJunctions& modes, const LawPtr& law);

}  // namespace drillbond::components
