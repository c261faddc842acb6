# The "one-view" preset (Table 1) with the two changes tuned on the development objects
# (docs/results.md): the original code's additive cross-type normalisation (p = 1.4, see
# one-view-additive.yaml) and a collision expert three times as steep (rate 300 / m instead of 100:
# a 12 mm penetration costs 35 instead of 2.5 in log likelihood, so grasps through the cloud no
# longer win on their contact terms).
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
      query_kernels: 5000
      initial_candidates: 50000
      normalisation: additive
      additive_p: 1.4
