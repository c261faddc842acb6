# The "one-view" preset (Table 1) with the original code's cross-type normalisation instead of Eq. 26:
# log ||L|| = log L_W + log L_C + log L_Q + (N_max - N_g) p log(mean link likelihood), p = 1.4
# (reference-parameters.md; p = 1 is exactly Eq. 26). Compared in docs/results.md.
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
      additive_p: 1.4
