// Plugin export of the MuJoCo hand driver (docs/simulation.md). Defaults are the protocol of
// ../shared/docs/evaluation.md.
#include "mujoco_driver.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
using poegrasp::mujoco_driver::Options;

poegrasp::ParamSchema schema() {
  const Options d;
  poegrasp::ParamSchema s;
  s.addRef("hand", poegrasp::ComponentKind::Hand).withDoc("the hand (its description becomes the MuJoCo model)");
  s.addDouble("friction", d.friction).range(0.01, 5).withDoc("sliding friction coefficient (evaluation.md: 0.6; sensitivity row 1.0)");
  s.addDouble("torsional_friction", d.torsional_friction).range(0, 0.1).withUnit("m").withDoc("torsional friction (condim 4)");
  s.addDouble("timestep", d.timestep).range(1e-4, 0.01).withUnit("s").withDoc("simulation time step");
  s.addInt("noslip_iterations", d.noslip_iterations).range(0, 1000).withDoc("noslip solver iterations (0: off; held objects then creep-slip)");
  s.addInt("condim", d.condim).range(3, 6).withDoc("contact dimensionality: 3, 4 (with torsional friction) or 6");
  s.addString("cone", d.cone).oneOf({"elliptic", "pyramidal"}).withDoc("friction cone");
  s.addBool("multiccd", d.multiccd).withDoc("several contact points per convex-convex pair (MuJoCo multiccd flag)");
  s.addDouble("contact_timeconst", d.contact_timeconst).range(1e-4, 1).withUnit("s")
      .withDoc("contact solref time constant (MuJoCo's default 0.02 lets a 10 N squeeze sink fingers 5-12 mm into a light object)");
  s.addDouble("wrist_timeconst", d.wrist_timeconst).range(1e-4, 1).withUnit("s")
      .withDoc("solref time constant of the weld driving the wrist (larger: a more compliant arm)");
  s.addDouble("contact_dampratio", d.contact_dampratio).range(1e-3, 10).withDoc("contact solref damping ratio");
  s.addDoubleList("contact_solimp", {d.contact_solimp[0], d.contact_solimp[1], d.contact_solimp[2]})
      .withDoc("contact solimp [dmin, dmax, width (m)]; MuJoCo's default [0.9, 0.95, 0.001]");
  s.addInt("solver_iterations", d.solver_iterations).range(1, 1000).withDoc("constraint solver iterations");
  s.addDouble("torque_limit", d.torque_limit).range(0, 100).withUnit("N m")
      .withDoc("actuator torque limit of every independent joint; 0: the URDF effort limits (1 N m: about 10 N at a fingertip)");
  s.addDouble("kp", d.kp).range(0.01, 10000).withUnit("N m/rad").withDoc("position gain of the finger actuators");
  s.addDouble("joint_damping", d.joint_damping).range(0, 100).withUnit("N m s/rad").withDoc("finger joint damping");
  s.addDouble("armature", d.armature).range(0, 1).withUnit("kg m^2").withDoc("finger joint armature");
  s.addBool("gravity_compensation", d.gravity_compensation).withDoc("cancel the hand links' weight");
  s.addDouble("object_mass", d.object_mass).range(0, 100).withUnit("kg").withDoc("object mass; 0: the object's own (0.1 kg default)");
  s.addDouble("slab_patch_size", d.slabs.patch_size).range(0.002, 0.2).withUnit("m")
      .withDoc("patch size of the surface-slab decomposition of concave objects without pieces");
  s.addDouble("slab_max_thickness", d.slabs.max_thickness).range(0.001, 0.1).withUnit("m").withDoc("largest slab thickness");
  s.addDouble("settle_time", d.settle_time).range(0, 10).withUnit("s").withDoc("the object settles before the hand arrives");
  s.addDouble("max_penetration", d.max_penetration).range(0, 0.1).withUnit("m").withDoc("penetration allowed at the pre-grasp");
  s.addDouble("approach_time", d.approach_time).range(0.01, 30).withUnit("s").withDoc("pre-grasp to grasp");
  s.addDouble("squeeze_time", d.squeeze_time).range(0.01, 10).withUnit("s").withDoc("squeeze duration");
  s.addDouble("squeeze_factor", d.squeeze_factor).range(0, 10).withDoc("q_target = q_grasp + factor (q_grasp - q_pregrasp)");
  s.addDouble("lift_height", d.lift_height).range(0.01, 2).withUnit("m").withDoc("wrist lift");
  s.addDouble("lift_speed", d.lift_speed).range(0.01, 2).withUnit("m/s").withDoc("wrist lift speed");
  s.addDouble("hold_time", d.hold_time).range(0, 60).withUnit("s").withDoc("hold after the lift");
  s.addDouble("success_height", d.success_height).range(0, 2).withUnit("m").withDoc("lowest point of a held object after the hold");
  s.addBool("disturbance", d.disturbance).withDoc("run the disturbance test (second verdict)");
  s.addDouble("disturbance_time", d.disturbance_time).range(0.01, 30).withUnit("s").withDoc("push time per direction");
  s.addDouble("disturbance_max_displacement", d.disturbance_max_displacement).range(1e-4, 1).withUnit("m")
      .withDoc("largest displacement passing the disturbance test");
  s.addDouble("disturbance_max_rotation", d.disturbance_max_rotation).range(1e-4, 3.2).withUnit("rad")
      .withDoc("largest rotation passing the disturbance test (15 deg)");
  return s;
}

std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext& ctx) {
  auto hand = ctx.get<poegrasp::Hand>(p, "hand");
  Options o;
  o.friction = p.getDouble("friction");
  o.contact_timeconst = p.getDouble("contact_timeconst");
  o.wrist_timeconst = p.getDouble("wrist_timeconst");
  o.contact_dampratio = p.getDouble("contact_dampratio");
  {
    const std::vector<double> si = p.getDoubleList("contact_solimp");
    if (si.size() != 3)
      throw poegrasp::InputError("mujoco_driver: contact_solimp: expected 3 numbers [dmin, dmax, width], got " + std::to_string(si.size()));
    for (int k = 0; k < 3; ++k) o.contact_solimp[static_cast<std::size_t>(k)] = si[static_cast<std::size_t>(k)];
  }
  o.torsional_friction = p.getDouble("torsional_friction");
  o.timestep = p.getDouble("timestep");
  o.noslip_iterations = static_cast<int>(p.getInt("noslip_iterations"));
  o.condim = static_cast<int>(p.getInt("condim"));
  if (o.condim != 3 && o.condim != 4 && o.condim != 6) p.fail("condim", "must be 3, 4 or 6");
  o.cone = p.getString("cone");
  o.solver_iterations = static_cast<int>(p.getInt("solver_iterations"));
  o.multiccd = p.getBool("multiccd");
  o.torque_limit = p.getDouble("torque_limit");
  o.kp = p.getDouble("kp");
  o.joint_damping = p.getDouble("joint_damping");
  o.armature = p.getDouble("armature");
  o.gravity_compensation = p.getBool("gravity_compensation");
  o.object_mass = p.getDouble("object_mass");
  o.slabs.patch_size = p.getDouble("slab_patch_size");
  o.slabs.max_thickness = p.getDouble("slab_max_thickness");
  if (o.slabs.min_thickness > o.slabs.max_thickness) o.slabs.min_thickness = o.slabs.max_thickness;
  o.settle_time = p.getDouble("settle_time");
  o.max_penetration = p.getDouble("max_penetration");
  o.approach_time = p.getDouble("approach_time");
  o.squeeze_time = p.getDouble("squeeze_time");
  o.squeeze_factor = p.getDouble("squeeze_factor");
  o.lift_height = p.getDouble("lift_height");
  o.lift_speed = p.getDouble("lift_speed");
  o.hold_time = p.getDouble("hold_time");
  o.success_height = p.getDouble("success_height");
  o.disturbance = p.getBool("disturbance");
  o.disturbance_time = p.getDouble("disturbance_time");
  o.disturbance_max_displacement = p.getDouble("disturbance_max_displacement");
  o.disturbance_max_rotation = p.getDouble("disturbance_max_rotation");
  try {
    return std::make_shared<poegrasp::mujoco_driver::Driver>(hand, o);
  } catch (const poegrasp::InputError& e) {
    p.fail("hand", e.what());
  }
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(mujoco_driver, poegrasp::ComponentKind::HandDriver,
                          "MuJoCo 2.2.2 execution of planned grasps: approach, squeeze, lift, hold, disturbance test",
                          schema, make);
