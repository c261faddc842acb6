# The DLR/HIT Hand II of the paper as a hand component (loaded by the urdf_hand plugin).
# Joint order (the default, depth-first URDF order): thumb, index, middle, ring, little; within a
# finger abduction, proximal, medial, distal (distal mimics medial 1:1).
poegrasp_config: 1
components:
  hand:
    class: urdf_hand
    params:
      urdf: dlr_hit2.urdf        # relative to this YAML file
