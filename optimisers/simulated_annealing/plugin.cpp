// Plugin export of simulated annealing with selection steps (Alg. 2).
#include "poegrasp/plugin/export.hpp"
#include "simulated_annealing.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addInt("steps", 500).range(1, 100000).withDoc("K, annealing steps (Table 1)");
  s.addDouble("t_first", 1.0).range(1e-6, 100).withDoc("T_1");
  s.addDouble("t_last", 0.1).range(1e-6, 100).withDoc("T_K");
  s.addIntList("selection_steps", {1, 50}).withDoc("1-based steps at which the top keep_fraction are kept (Eq. 26)");
  s.addDouble("keep_fraction", 0.1).range(1e-6, 1).withDoc("p of Alg. 2");
  s.addDouble("energy", 0.05).range(1e-9, 1e6).withDoc("accept a worse step with exp(dlogL / (energy T))");
  s.addDouble("position_step", 0.002).range(0, 1).withUnit("m").withDoc("wrist step at T = 1");
  s.addDouble("orientation_kappa", 1000.0).range(1e-3, 1e9).withDoc("vMF concentration of the wrist step at T = 1 (divided by T^2)");
  s.addDouble("joint_step", 0.015708).range(0, 1).withUnit("rad").withDoc("joint step at T = 1");
  s.addBool("bounded_acceptance", true)
      .withDoc("evaluate a proposal only as far as the acceptance test needs (same grasps, faster); false: in full");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::optimisers::SimulatedAnnealingOptions o;
  o.steps = static_cast<int>(p.getInt("steps"));
  o.t_first = p.getDouble("t_first");
  o.t_last = p.getDouble("t_last");
  o.selection_steps.clear();
  for (auto s : p.getIntList("selection_steps")) {
    if (s < 1 || s > o.steps) p.fail("selection_steps", "each step must be in [1, steps = " + std::to_string(o.steps) + "]");
    o.selection_steps.push_back(static_cast<int>(s));
  }
  o.keep_fraction = p.getDouble("keep_fraction");
  o.energy = p.getDouble("energy");
  o.position_step = p.getDouble("position_step");
  o.orientation_kappa = p.getDouble("orientation_kappa");
  o.joint_step = p.getDouble("joint_step");
  o.bounded_acceptance = p.getBool("bounded_acceptance");
  return std::make_shared<poegrasp::optimisers::SimulatedAnnealing>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(simulated_annealing, poegrasp::ComponentKind::Optimiser,
                          "simulated annealing with selection steps (Alg. 2, Table 1)", schema, make);
