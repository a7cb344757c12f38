<?xml version="1.0"?>
<!-- A two-joint arm with its own hand for the UI tests: the hand is bolted to the flange
     turned 90 deg about z and 10 mm out; one finger (the other mimics it), a fixed one. -->
<robot name="ui_arm_with_hand">
  <link name="base"/>
  <link name="upper"/>
  <link name="flange"/>
  <link name="hand">
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.06 0.04 0.04"/></geometry></collision>
  </link>
  <link name="left">
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.004 0.02 0.06"/></geometry></collision>
  </link>
  <link name="right">
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.004 0.02 0.06"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="100" velocity="3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="flange"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="100" velocity="3"/>
  </joint>
  <joint name="flange_hand" type="fixed">
    <parent link="flange"/>
    <child link="hand"/>
    <origin xyz="0 0 0.01" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="finger" type="prismatic">
    <parent link="hand"/>
    <child link="left"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.025" effort="100" velocity="0.1"/>
  </joint>
  <joint name="finger_mimic" type="prismatic">
    <parent link="hand"/>
    <child link="right"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" effort="100" velocity="0.1"/>
    <mimic joint="finger"/>
  </joint>
  <joint name="finger_fixed" type="fixed">
    <parent link="hand"/>
    <child link="camera"/>
    <origin xyz="0 0.03 0.02" rpy="0 0 0"/>
  </joint>
  <link name="camera"/>
</robot>
