<robot name="two">
  <link name="palm"><collision><geometry><box size="0.05 0.05 0.02"/></geometry></collision></link>
  <link name="finger"><collision><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="palm"/><child link="finger"/><origin xyz="0 0 0.01" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
</robot>
