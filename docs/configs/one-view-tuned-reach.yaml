# one-view-tuned-p2.yaml with the pre-grasp reachability limit of the collision expert: a grasp
# whose pre-grasp (the start of its transferred approach) puts a link more than 5 mm into the
# cloud or the table is unreachable (log W -= 1000), so the next grasp is executed instead
# (the paper prunes unreachable grasps and plans a collision-free approach to the pre-grasp,
# Sec. 4.2). 5 mm is the simulator's limit for an infeasible start (evaluation.md).
poegrasp_config: 1
components:
  hand:
    class: urdf_hand
    params:
      urdf: ../../hands/dlr_hit2/dlr_hit2.urdf
  contact:
    class: contact_expert
  configuration:
    class: configuration_expert
  collision:
    class: collision_expert
    params:
      rate: 300.0
      pregrasp_limit: 0.005
  annealing:
    class: simulated_annealing
    params:
      steps: 500
      t_first: 1.0
      t_last: 0.1
      selection_steps: [1, 50]
      keep_fraction: 0.1
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing"]
      query_kernels: 5000
      initial_candidates: 50000
      normalisation: additive
      additive_p: 2.0
