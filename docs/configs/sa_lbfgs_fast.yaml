# Time to quality with analytic gradients (issue 7, docs/performance.md, Update 21): Alg. 2's
# first selection on 15,000 seed grasps (Table 1: 50,000) keeping 10 %, a short L-BFGS climb
# (NLopt's LD_LBFGS, 6 evaluations of Eq. 23 with its gradient) of the best half of the 1,500
# kept, 20 annealing steps with a selection at step 8 (keep 10 %), then L-BFGS 40 on the 150
# survivors. The climb puts each kept seed near its basin's top before the annealing compares
# them, so the selection keeps basins rather than lucky seeds; the gradient costs about two
# evaluations, so both climbs together cost less than sa_nlopt_fast.yaml's BOBYQA 220. On the
# one-view mug scene it takes 22.5-25 % of the one-view annealing preset's optimisation time and
# reaches its median top-10 Eq. 26 value at 15 of seeds 1-20 (sa_nlopt_fast.yaml: 9 of 20).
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
  select:
    class: simulated_annealing
    params: {steps: 1, selection_steps: [1], keep_fraction: 0.1}
  climb:
    class: nlopt_refinement
    params: {algorithm: lbfgs, max_evaluations: 6, max_candidates: 750}
  annealing:
    class: simulated_annealing
    params: {steps: 20, selection_steps: [8], keep_fraction: 0.1}
  refine:
    class: nlopt_refinement
    params: {algorithm: lbfgs, max_evaluations: 40}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@select", "@climb", "@annealing", "@refine"]
      query_kernels: 5000
      initial_candidates: 15000
