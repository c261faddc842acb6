# Optimiser comparison (docs/optimisers.md): the one-view preset's experts, query densities and
# seeds, with the optimiser chain ["@refine"]: L-BFGS with the experts' analytic gradients.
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
  refine:
    class: nlopt_refinement
    params: {algorithm: lbfgs, max_evaluations: 60, max_candidates: 500}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@refine"]
      query_kernels: 5000
      initial_candidates: 50000
