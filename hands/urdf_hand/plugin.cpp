// Plugin export of UrdfHand: a Hand component (Eq. 22 forward kinematics + convex link geometry)
// built from a URDF file alone, so that a new hand needs a URDF and a hand.yaml, no C++
// (docs/hands.md).
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addPath("urdf").withDoc("the hand's URDF file (relative to the config file); its root link is the wrist frame");
  s.addStringList("joint_order", {})
      .withDoc("every non-fixed joint, in the order of the joint vector; empty: depth-first URDF order");
  s.addStringList("contact_links", {}).withDoc("links that get contact models (Eq. 11); empty: every link with geometry");
  s.addInt("primitive_segments", 24).range(6, 256).withDoc("polygon sides approximating <cylinder> and <sphere>");
  return s;
}

std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::UrdfHandOptions o;
  o.joint_order = p.getStringList("joint_order");
  o.contact_links = p.getStringList("contact_links");
  o.primitive_segments = static_cast<int>(p.getInt("primitive_segments"));
  try {
    return poegrasp::UrdfHand::fromFile(p.getPath("urdf"), o);
  } catch (const poegrasp::InputError& e) {
    p.fail("urdf", e.what());  // names the config file, line and key as well
  }
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(urdf_hand, poegrasp::ComponentKind::Hand,
                          "a hand from a URDF file: kinematics, mimic couplings, convex link geometry", schema, make);
