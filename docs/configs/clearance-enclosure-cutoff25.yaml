# clearance-enclosure.yaml with the original implementation's query cut-off: a link's query
# density keeps its kernels up to 25 below their peak instead of 12 (reference-parameters.md),
# so its reach grows from 17 to 25 mm. The best 7-view configuration of sessions 19-20
# (docs/results.md). Otherwise the same: wide-reach-point-sum-clearance.yaml with the enclosure
# expert (experts/enclosure, not one of the paper's experts) at weight 60.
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
      rate: 100.0
      penetration: point_sum
      pregrasp_limit: 0.005
      # The clearance check: 0.1 % of the way back along the approach (the grasp pose, to a tenth
      # of a millimetre), weight 1, the links inflated by 1.5 mm; then the original's four checks.
      approach_points: [0.001, 0.142857142857, 0.285714285714, 0.571428571429, 1.0]
      approach_weights: [1.0, 0.1, 0.2, 0.5, 1.0]
      approach_inflation: [0.0015, 0.0, 0.0, 0.005, 0.01]
  enclosure:
    class: enclosure_expert
    params:
      weight: 60.0
      stage: selection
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
      experts: ["@contact", "@configuration", "@collision", "@enclosure"]
      optimisers: ["@annealing"]
      bandwidth: fixed
      query_kernels: 5000
      initial_candidates: 50000
      normalisation: additive
      additive_p: 2.0
      query_cutoff: 25
