# one-view-tuned-p2-bw5.yaml with 1000 annealing steps instead of Table 1's 500: the temperature
# falls from 1 to 0.1 over twice as many steps, so the 500 grasps kept after the second
# selection step are refined twice as long. The best 1-view first-choice rate so far
# (docs/results.md, session 8): 21/60 against 19/60 with 500 steps, on the same 60 scans; a
# paired difference of 4 trials against 2, not proven (sign test p = 0.69). Plans take 15 % longer.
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
  annealing:
    class: simulated_annealing
    params:
      steps: 1000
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
      bandwidth: fixed
      query_kernels: 5000
      initial_candidates: 50000
      normalisation: additive
      additive_p: 2.0
