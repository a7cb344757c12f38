<?xml version="1.0"?>
<!-- A two-joint arm for the UI tests: just enough for a robot declaration to check. -->
<robot name="ui_arm">
  <link name="base"/>
  <link name="upper"/>
  <link name="flange"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="100" velocity="3"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="upper"/>
    <child link="flange"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="100" velocity="3"/>
  </joint>
</robot>
