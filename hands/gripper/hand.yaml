# The two-finger gripper as a hand component (loaded by the urdf_hand plugin; no C++ needed).
poegrasp_config: 1
components:
  hand:
    class: urdf_hand
    params:
      urdf: gripper.urdf        # relative to this YAML file
