<?xml version="1.0"?>
<!-- A two-finger parallel gripper, to show that a hand needs only a URDF and a hand.yaml.
     Root link palm = the wrist frame: fingers point along +y, the jaws close along x.
     left_slide moves the left finger along +x (0 closed, 0.04 open); right_slide mimics it 1:1
     and, its frame being turned by pi about y, moves the right finger along -x. -->
<robot name="gripper">
  <link name="palm">
    <collision>
      <origin xyz="0 0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.04 0.03"/></geometry>
    </collision>
    <collision>
      <!-- the flange: a cylinder along -y (URDF cylinders are along z; roll pi/2 turns z to -y) -->
      <origin xyz="0 -0.01 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="left_slide" type="prismatic">
    <parent link="palm"/><child link="left_finger"/>
    <origin xyz="0.01 0.04 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="20"/>
  </joint>
  <link name="left_finger">
    <collision><geometry><mesh filename="meshes/finger.obj"/></geometry></collision>
  </link>
  <joint name="left_tip_joint" type="fixed">
    <parent link="left_finger"/><child link="left_tip"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
  </joint>
  <link name="left_tip"/>

  <joint name="right_slide" type="prismatic">
    <parent link="palm"/><child link="right_finger"/>
    <origin xyz="-0.01 0.04 0" rpy="0 3.14159265359 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="20"/>
    <mimic joint="left_slide" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger">
    <collision><geometry><mesh filename="meshes/finger.obj"/></geometry></collision>
  </link>
  <joint name="right_tip_joint" type="fixed">
    <parent link="right_finger"/><child link="right_tip"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
  </joint>
  <link name="right_tip"/>
</robot>
