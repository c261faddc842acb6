# seven-views-tuned.yaml with the additive normalisation's p at 2.0, the top of the original code's range
# (1.4 to 2.0, reference-parameters.md): a type with fewer contact links pays more for each link it
# lacks, so the power grasps win over pinches more often. Chosen by re-ranking the saved plans of
# the 1-view tuned run (docs/results.md, session 3), then run whole.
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
      query_kernels: 2000
      initial_candidates: 2500
      normalisation: additive
      additive_p: 2.0
