# Time to quality with seeds shared out by a pilot (issue 7, docs/performance.md, Update 23):
# sa_lbfgs_fast.yaml's chain on 17,000 seed grasps of which the first 3,000 are a pilot in equal
# shares (seed_pilot_fraction 0.17647). The pilot goes through a selection step (keep 10 %,
# Eq. 24-26) and the other 14,000 seeds go to the types in proportion to their counts among those
# kept, above a floor of a quarter of an equal share (planner `seed_pilot_fraction`,
# `seed_pilot_keep`, `seed_floor`; not in the paper).
# On a mug, the pinch with support fills the annealer's whole top 10 at most seeds; equal shares
# give it 3,000 seeds, the pilot 6,000-8,600. On the one-view mug scene it reaches the one-view
# annealing preset's median top-10 Eq. 26 value at 44 of seeds 1-50 in 21.7-23.4 % of its
# optimisation time (sa_lbfgs_fast.yaml: 36 of 50).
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
    class: selection
    params: {keep_fraction: 0.1}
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
      initial_candidates: 17000
      seed_pilot_fraction: 0.17647
