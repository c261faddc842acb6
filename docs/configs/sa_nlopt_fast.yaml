# Time to quality (issue 7, docs/performance.md): 15,000 seed grasps (Table 1: 50,000), 30
# annealing steps with selection steps 1 and 15 (keep 10 %), then BOBYQA (300 evaluations) on the
# 150 survivors. On the one-view mug scene (seeds 1-3) it reaches the median top-10 Eq. 26 value
# of the one-view annealing preset in 19-23 % of its optimisation time (session 4; the 20-step,
# BOBYQA-200 chain of session 3 fell just short once the annealer's selection steps got cheaper).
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
    params: {steps: 30, selection_steps: [1, 15], keep_fraction: 0.1}
  refine:
    class: nlopt_refinement
    params: {algorithm: bobyqa, max_evaluations: 300}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing", "@refine"]
      query_kernels: 5000
      initial_candidates: 15000
