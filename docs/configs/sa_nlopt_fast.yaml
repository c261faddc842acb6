# Time to quality (issue 7, docs/performance.md, Updates 6 and 10): 13,000 seed grasps (Table 1:
# 50,000), 40 annealing steps with selection steps 1 and 15 (keep 10 %), then BOBYQA (220
# evaluations, first joint steps 0.02 rad) on the 130 survivors. On the one-view mug scene it
# takes 22.5-25 % of the one-view annealing preset's optimisation time and reaches its median
# top-10 Eq. 26 value at 8 of seeds 1-10 (short at 9 and 10); at 7 since session 13's
# single-precision Alg. 1 (seed 1 short by 0.15), and at only 3 of seeds 11-20
# (docs/performance.md, Update 13). Session 6-9's 15,000 seeds and
# BOBYQA 240 took 26-31 % and reached it at 7 of them.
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
    params: {steps: 40, selection_steps: [1, 15], keep_fraction: 0.1}
  refine:
    class: nlopt_refinement
    params: {algorithm: bobyqa, max_evaluations: 220, initial_step_joint: 0.02}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing", "@refine"]
      query_kernels: 5000
      initial_candidates: 13000
