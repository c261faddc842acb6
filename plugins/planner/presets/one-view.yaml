# poegrasp preset "one-view": Table 1, first row (1 view): K_Q = 5000, 50000 initial candidates,
# 500 annealing steps from T = 1 to 0.1, selection at steps 1 and 50 keeping 10 % each time
# (50000 -> 5000 -> 500 final candidates). Override any number with --set NAME.params.KEY=VALUE.
poegrasp_config: 1
components:
  hand:
    class: urdf_hand
    params:
      urdf: ../../../hands/dlr_hit2/dlr_hit2.urdf
  contact:
    class: contact_expert
  configuration:
    class: configuration_expert
  collision:
    class: collision_expert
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
