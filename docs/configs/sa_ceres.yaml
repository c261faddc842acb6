# Optimiser comparison (docs/optimisers.md): the one-view preset's experts, query densities and
# seeds, with the optimiser chain ["@annealing", "@refine"].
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
    params: {steps: 100, selection_steps: [1, 10], keep_fraction: 0.1}
  refine:
    class: ceres_refinement
    params: {max_iterations: 20}
  planner:
    class: grasp_planner
    params:
      hand: "@hand"
      experts: ["@contact", "@configuration", "@collision"]
      optimisers: ["@annealing", "@refine"]
      query_kernels: 5000
      initial_candidates: 50000
