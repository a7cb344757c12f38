<?xml version="1.0"?>
<!-- The test gripper with a narrow housing 108 mm deep: it reaches 2 mm short of the
     finger tips, into a part held halfway up. Mount face at z = 0, approach +z, the
     fingers close along x, 50 mm apart when open, their tips 110 mm from the mount. -->
<robot name="test_gripper">
  <link name="housing">
    <collision>
      <origin xyz="0 0 0.054" rpy="0 0 0"/>
      <geometry><box size="0.03 0.06 0.108"/></geometry>
    </collision>
  </link>
  <link name="left">
    <collision>
      <origin xyz="-0.002 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.004 0.02 0.06"/></geometry>
    </collision>
  </link>
  <link name="right">
    <collision>
      <origin xyz="0.002 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.004 0.02 0.06"/></geometry>
    </collision>
  </link>
  <link name="camera">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.02"/></geometry>
    </collision>
  </link>
  <!-- q is how far each finger has moved in from fully open. -->
  <joint name="finger_left" type="prismatic">
    <parent link="housing"/>
    <child link="left"/>
    <origin xyz="-0.025 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.025" effort="100" velocity="0.1"/>
  </joint>
  <joint name="finger_right" type="prismatic">
    <parent link="housing"/>
    <child link="right"/>
    <origin xyz="0.025 0 0.05" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" effort="100" velocity="0.1"/>
    <mimic joint="finger_left"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="housing"/>
    <child link="camera"/>
    <origin xyz="0 0.04 0.02" rpy="0 0 0"/>
  </joint>
</robot>

