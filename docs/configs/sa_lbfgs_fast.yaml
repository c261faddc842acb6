# Time to quality with analytic gradients (issue 7, docs/performance.md, Update 21): 17,000 seed
# grasps (Table 1: 50,000), 40 annealing steps with selection steps 1 and 15 (keep 10 %), then
# L-BFGS (NLopt's LD_LBFGS, 40 evaluations of Eq. 23 and its gradient) on the 170 survivors.
# The gradient (Objective::likelihoodGradient) costs about two evaluations, so L-BFGS's 40 cost
# a third of BOBYQA's 220 in sa_nlopt_fast.yaml, and the time goes to more seeds instead. On the
# one-view mug scene it takes 22.5-23.5 % of the one-view annealing preset's optimisation time
# and reaches its median top-10 Eq. 26 value at 14 of seeds 1-20 (sa_nlopt_fast.yaml: 9 of 20).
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
    params: {algorithm: lbfgs, max_evaluations: 40}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing", "@refine"]
      query_kernels: 5000
      initial_candidates: 17000
