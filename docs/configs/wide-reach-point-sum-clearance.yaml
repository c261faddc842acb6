# wide-reach-point-sum.yaml with a clearance at the grasp pose: one more collision check, at the
# grasp pose itself with the links inflated by 1.5 mm (about the scans' depth noise at 0.7 m,
# evaluation.md), so that a link resting on the seen surface pays for the points within 1.5 mm
# of it and the optimum sits just off the surface; the squeeze closes the fingers onto it. On the
# 20 development objects with 7 views over 3 seeds (docs/results.md, session 16): first choice
# 23/60 (wide-reach-point-sum: 21/60), the hand 0.16 mm into the true mesh at the grasp pose on
# average, 95th percentile 1.04 mm (0.71 and 2.63 mm).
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
