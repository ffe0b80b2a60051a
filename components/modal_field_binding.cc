#include "components/modal_field_binding.h"

#include "components/modal_torque.h"

namespace drillbond::components {

namespace {

void bond_to_every_mode_junction(BondGraph& g, const ModalJunctions& modes, const std::string& field) {
  for (std::size_t pl = 0; pl < modes.planes; ++pl)
    for (std::size_t n = 1; n <= modes.modes; ++n)
      g.add_bond(modal_junction_id(modes.owner, pl, n), field, modes.where);
}

}  // namespace

std::string modal_junction_id(const std::string& owner, std::size_t plane, std::size_t n) {
  return owner + (plane ? ".y" : ".x") + ".mode" + std::to_string(n);
}
std::string modal_torque_source_id(const std::string& owner, std::size_t plane, std::size_t n) {
  return modal_junction_id(owner, plane, n) + ".torque";
}
std::string modal_stiffness_field_id(const std::string& owner) { return owner + ".modes.stiffness"; }
std::string modal_mud_drag_id(const std::string& owner) { return owner + ".mud_drag"; }

void bind_modal_stiffness_field(BondGraph& g, const ModalJunctions& modes, const ModalStiffness& stiffness) {
  const auto N = static_cast<Eigen::Index>(modes.modes), P = static_cast<Eigen::Index>(modes.planes);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(P * N, P * N);
  for (Eigen::Index pl = 0; pl < P; ++pl) {
    for (Eigen::Index n = 0; n < N; ++n) K(pl * N + n, pl * N + n) = stiffness.diagonal[static_cast<std::size_t>(n)];
    if (stiffness.geometric.size() > 0) K.block(pl * N, pl * N, N, N) += stiffness.geometric;
  }
  if (stiffness.torque_conservative.size() > 0) {
    K.topRightCorner(N, N) = stiffness.torque_conservative;
    K.bottomLeftCorner(N, N) = -stiffness.torque_conservative;
  }
  const std::string field = modal_stiffness_field_id(modes.owner);
  Element e = make_element(field, ElementKind::CField, modes.owner, modes.where,
                           std::make_shared<MatrixFieldLaw>(std::move(K)));
  e.initial_state = stiffness.initial_displacement;
  g.add_element(std::move(e));
  bond_to_every_mode_junction(g, modes, field);
  if (stiffness.torque_end.size() > 0)
    add_torque_end_sources(
        g, stiffness.torque_end, field, modes.owner, modes.where,
        [&modes](std::size_t pl, std::size_t n) { return modal_junction_id(modes.owner, pl, n); },
        [&modes](std::size_t pl, std::size_t n) { return modal_torque_source_id(modes.owner, pl, n); });
}

void bind_mud_drag_field(BondGraph& g, const ModalJunctions& modes, const LawPtr& law) {
  if (!law) return;
  g.add_element(make_element(modal_mud_drag_id(modes.owner), ElementKind::RField, modes.owner, modes.where, law));
  bond_to_every_mode_junction(g, modes, modal_mud_drag_id(modes.owner));
}

}  // namespace drillbond::components
