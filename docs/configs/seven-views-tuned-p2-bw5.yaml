# seven-views-tuned-p2.yaml with the query densities' position bandwidth fixed at the contact model's
# 5 mm (`bandwidth: fixed`, the original code's choice) instead of Silverman's rule (8.3 mm on
# average on the 1-view mug), as one-view-tuned-p2-bw5.yaml. With 7 views (docs/results.md,
# session 7) the first choice does not change (16/60 with either bandwidth), the best grasp of
# the second type does (1st or 2nd choice 25/60 against 20/60), and plans take half the time.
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
      selection_steps: []
      keep_fraction: 1.0
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing"]
      bandwidth: fixed
      query_kernels: 2000
      initial_candidates: 2500
      normalisation: additive
      additive_p: 2.0
