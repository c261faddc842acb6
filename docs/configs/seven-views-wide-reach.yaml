# 7 views with the 1-view search: one-view-tuned-p2-bw5-s1000.yaml (50,000 seed grasps, K_Q = 5000,
# selection steps at 1 and 50 keeping 10 %, 1000 annealing steps, the fixed 5 mm bandwidth,
# additive normalisation p = 2) plus the collision expert's pre-grasp reachability limit of
# seven-views-tuned-reach.yaml (a pre-grasp more than 5 mm into the cloud or the table is
# unreachable, log W -= 1000). Table 1's 7-view row searches 2,500 seeds without selection steps;
# on our scans the wider search finds better grasps (docs/results.md, session 11).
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
