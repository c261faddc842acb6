# Time to quality (issue 7, docs/performance.md, Update 6): 15,000 seed grasps (Table 1: 50,000),
# 40 annealing steps with selection steps 1 and 15 (keep 10 %), then BOBYQA (240 evaluations,
# first joint steps 0.02 rad) on the 150 survivors. On the one-view mug scene (seeds 1-5) it
# reaches the median top-10 Eq. 26 value of the one-view annealing preset in 23-25 % of its
# optimisation time. (Session 4's 30 steps and BOBYQA 300 with NLopt's default steps fell short
# once the annealer got faster in session 5.)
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
    params: {algorithm: bobyqa, max_evaluations: 240, initial_step_joint: 0.02}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing", "@refine"]
      query_kernels: 5000
      initial_candidates: 15000
