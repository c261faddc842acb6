# one-view-tuned-p2.yaml with the query densities' position bandwidth fixed at the contact model's
# 5 mm (`bandwidth: fixed`, the original code's choice) instead of Silverman's rule (8.3 mm on
# average on the 1-view mug). Chosen by the 1-view runs of docs/results.md, session 7: 19/60
# first choices lift against 16/60 with Silverman's bandwidth, and plans take 25 % less time.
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
      bandwidth: fixed
      query_kernels: 5000
      initial_candidates: 50000
      normalisation: additive
      additive_p: 2.0
