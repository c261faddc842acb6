# seven-views-wide-reach.yaml (it serves 1 and 7 views) with the original implementation's
# collision cost: penetration: point_sum, the sum over every cloud point inside a link of
# exp(100 d) - 1 (reference-parameters.md), instead of the paper's deepest penetration (with
# rate 300 there). On the 20 development objects over 3 seeds (docs/results.md, session 12):
# first choice 21/60 with 7 views and 20/60 with 1 view (the deepest: 20/60 and 21/60), the hand
# 0.71 mm into the true mesh on average with 7 views and 1.49 mm with 1 view (5.06 and 3.28 mm),
# the disturbance test 14/60 and 12/60 (9/60 and 12/60). Plans take 15-20 % longer.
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
