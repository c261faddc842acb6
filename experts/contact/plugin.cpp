// Plugin export of the contact expert (Eq. 21, 23).
#include "contact_expert.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addBool("weight_by_match", false)
      .withDoc("scale each query density by its raw weight sum relative to the type's largest (the original's option)");
  s.addInt("max_neighbours", 0).range(0, 1000)
      .withDoc("sum only the k nearest kernels within the cut-off (the paper's speed-up, the original's k = 100); 0: all");
  s.addInt("max_leaves", 0).range(0, 1000000)
      .withDoc("approximate search: visit at most this many tree leaves per link, nearest bound first; 0: exact");
  s.addDouble("neighbourhood_reach", 0.03).range(0.0, 1.0)
      .withDoc("m: each link of an annealing candidate keeps the kernels within reach of poses this near (faster, same values); 0: off");
  s.addDouble("neighbourhood_turn", 0.3).range(0.0, M_PI)
      .withDoc("rad: the rotation those neighbour lists allow for");
  s.addInt("neighbourhood_budget", std::int64_t(64) << 20).range(0, 2147483648.0)
      .withDoc("the neighbour lists' memory: at most this many kernel indices (4 bytes each), an equal share per candidate");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::experts::ContactExpertOptions o;
  o.weight_by_match = p.getBool("weight_by_match");
  o.max_neighbours = static_cast<int>(p.getInt("max_neighbours"));
  o.max_leaves = static_cast<int>(p.getInt("max_leaves"));
  o.neighbourhood_reach = p.getDouble("neighbourhood_reach");
  o.neighbourhood_turn = p.getDouble("neighbourhood_turn");
  o.neighbourhood_budget = p.getInt("neighbourhood_budget");
  return std::make_shared<poegrasp::experts::ContactExpert>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(contact_expert, poegrasp::ComponentKind::Expert,
                          "contact expert: query densities at the link poses (Eq. 21, 23)", schema, make);
