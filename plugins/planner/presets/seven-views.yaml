# poegrasp preset "seven-views": Table 1, second row (7 views): K_Q = 2000, 2500 initial
# candidates, 500 annealing steps from T = 1 to 0.1, no selection steps (all 2500 kept).
# Override any number with --set NAME.params.KEY=VALUE.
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
      selection_steps: []
      keep_fraction: 1.0
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing"]
      query_kernels: 2000
      initial_candidates: 2500
