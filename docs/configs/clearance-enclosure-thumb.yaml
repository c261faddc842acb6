# clearance-enclosure-cutoff25.yaml with a required thumb: where the enclosure expert's kinematic
# squeeze on the cloud leaves all three of the thumb's links off the seen surface, the grasp's
# log W loses 30 more (experts/enclosure: required_links, required_weight). On the benchmark
# (docs/results.md, Session 22) it changes 3 of 240 trials against the file it extends, all up:
# over seeds 1-6, 7 views 49/120 (against 47/120) and 1 view 35/120 (against 34/120).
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
      required_links: [thumb_proximal, thumb_medial, thumb_distal]
      required_weight: 30.0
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
