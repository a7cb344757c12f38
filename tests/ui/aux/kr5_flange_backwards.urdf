<?xml version="1.0"?>
<!-- For tests/ui/motion_tool_points_into_arm.asm: the standard library's kr5_sixx.urdf with its flange frame turned the wrong way (flange_joint rpy 0 -90 deg 0, not +90 deg), so that its +z points back into the wrist. -->
<!--
  kr5_sixx.urdf - a 6-axis arm modelled on the KUKA KR 5 sixx R650, for asmc's standard library.

  Written for asmc from the published kinematic dimensions (the joint origins, axes and
  limits recorded in FACTS.md, which come from the public a-price/KR5sixxR650WP_description
  URDF). No file of that package and no KUKA CAD data is copied here; the collision and
  visual shapes are our own PRIMITIVES (boxes and cylinders, no meshes), sized so that they
  enclose the real arm's body (checked against surface samples of the upstream meshes:
  everything is enclosed to within about 1 mm, except link_6's small spigot, see below).

  Conventions
  - Joint names, origins, axes, zero pose and signs follow that description (all joint
    origins have rpy 0): at q = 0 the upper arm points straight up (+z) and the forearm
    along +x. They are NOT the KUKA controller's A1..A6 signs and zero.
  - Limits are the description's ranges written exactly in degrees (FACTS.md gives them
    rounded to 4 decimals); velocities are the description's (KUKA's published axis speeds);
    efforts are our estimates (the description has none).
  - "flange" is a massless frame like ROS-Industrial's tool0: origin on the flange face,
    +z pointing out of the face.
  - Masses total 29 kg (links 1-6: the description's CAD-derived masses, rounded; the base
    takes the rest);
    inertia tensors are those of the primitives with uniform density.
  - Collision primitives of neighbouring links overlap at the joints (use an
    allowed-collision matrix); links two or more joints apart are clear at q = 0.
    Beyond about |A5| = 95 deg the flange disc (66 mm) grazes the inside of the forearm
    fork (58 mm slot) by up to 4 mm; the upstream meshes do the same beyond about 100 deg.

  SPDX-License-Identifier: MIT OR Apache-2.0
-->
<robot name="kr5_sixx">

  <material name="kuka_orange"><color rgba="0.95 0.45 0.05 1"/></material>
  <material name="kuka_black"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="kuka_grey"><color rgba="0.6 0.6 0.62 1"/></material>

  <!-- base: 201 mm square foot plate, round column, the slightly wider A1 turntable ring (top at z = 0.211), and a connector housing and a lug at the back (-x) -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.016822 0 0.095075" rpy="0 0 0"/>
      <mass value="11.7"/>
      <inertia ixx="0.0770096" ixy="0" ixz="-0.00497209" iyy="0.0974594" iyz="0" izz="0.0796852"/>
    </inertial>
    <visual name="base_plate">
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.201 0.201 0.025"/></geometry>
      <material name="kuka_black"/>
    </visual>
    <visual name="base_column">
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1005" length="0.15"/></geometry>
      <material name="kuka_black"/>
    </visual>
    <visual name="base_turntable">
      <origin xyz="0 0 0.1755" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1085" length="0.071"/></geometry>
      <material name="kuka_black"/>
    </visual>
    <visual name="base_connector">
      <origin xyz="-0.1255 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.083 0.116 0.13"/></geometry>
      <material name="kuka_black"/>
    </visual>
    <visual name="base_lug">
      <origin xyz="-0.111 0 0.193" rpy="0 0 0"/>
      <geometry><box size="0.032 0.048 0.036"/></geometry>
      <material name="kuka_black"/>
    </visual>
    <collision name="base_plate">
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.201 0.201 0.025"/></geometry>
    </collision>
    <collision name="base_column">
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1005" length="0.15"/></geometry>
    </collision>
    <collision name="base_turntable">
      <origin xyz="0 0 0.1755" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1085" length="0.071"/></geometry>
    </collision>
    <collision name="base_connector">
      <origin xyz="-0.1255 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.083 0.116 0.13"/></geometry>
    </collision>
    <collision name="base_lug">
      <origin xyz="-0.111 0 0.193" rpy="0 0 0"/>
      <geometry><box size="0.032 0.048 0.036"/></geometry>
    </collision>
  </link>

  <!-- A1: -170 .. +170 deg, 375 deg/s -->
  <joint name="shoulder_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.203" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="150" velocity="6.545"/>
  </joint>

  <!-- A1 turret and, above it, the A2 gearbox housing, set forward (+x); its sloping back is modelled as steps -->
  <link name="link_1">
    <inertial>
      <origin xyz="0.036613 -0.007083 0.08322" rpy="0 0 0"/>
      <mass value="5.8"/>
      <inertia ixx="0.0454769" ixy="0.0010973" ixz="-0.0101384" iyy="0.0533446" iyz="0.00245178" izz="0.0478026"/>
    </inertial>
    <visual name="link_1_turret">
      <origin xyz="0.008 0 0.0195" rpy="0 0 0"/>
      <geometry><box size="0.234 0.222 0.081"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_1_housing_low">
      <origin xyz="0.0355 -0.006 0.08" rpy="0 0 0"/>
      <geometry><box size="0.249 0.198 0.04"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_1_housing_mid">
      <origin xyz="0.0585 -0.0155 0.12" rpy="0 0 0"/>
      <geometry><box size="0.205 0.179 0.04"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_1_housing_top">
      <origin xyz="0.0755 -0.0155 0.178" rpy="0 0 0"/>
      <geometry><box size="0.171 0.179 0.076"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <collision name="link_1_turret">
      <origin xyz="0.008 0 0.0195" rpy="0 0 0"/>
      <geometry><box size="0.234 0.222 0.081"/></geometry>
    </collision>
    <collision name="link_1_housing_low">
      <origin xyz="0.0355 -0.006 0.08" rpy="0 0 0"/>
      <geometry><box size="0.249 0.198 0.04"/></geometry>
    </collision>
    <collision name="link_1_housing_mid">
      <origin xyz="0.0585 -0.0155 0.12" rpy="0 0 0"/>
      <geometry><box size="0.205 0.179 0.04"/></geometry>
    </collision>
    <collision name="link_1_housing_top">
      <origin xyz="0.0755 -0.0155 0.178" rpy="0 0 0"/>
      <geometry><box size="0.171 0.179 0.076"/></geometry>
    </collision>
  </link>

  <!-- A2: -100 .. +135 deg, 300 deg/s -->
  <joint name="shoulder_pitch" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.075 0.0735 0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453292519943295" upper="2.356194490192345" effort="150" velocity="5.236"/>
  </joint>

  <!-- upper arm (270 mm between the A2 and A3 axes): round hubs on both axes joined by a beam; it sits beside the column at +y -->
  <link name="link_2">
    <inertial>
      <origin xyz="0.004608 0.037492 0.120052" rpy="0 0 0"/>
      <mass value="4.6"/>
      <inertia ixx="0.0690453" ixy="-0.000159132" ixz="-8.09456e-05" iyy="0.0734856" iyz="0.000920959" izz="0.0142111"/>
    </inertial>
    <visual name="link_2_a2_hub">
      <origin xyz="0 0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.094" length="0.122"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_2_beam">
      <origin xyz="0.012 0.045 0.135" rpy="0 0 0"/>
      <geometry><box size="0.152 0.102 0.27"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_2_fillet">
      <origin xyz="-0.07 0.045 0.2425" rpy="0 0 0"/>
      <geometry><box size="0.012 0.102 0.055"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_2_a3_hub">
      <origin xyz="0 0.027 0.27" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.082" length="0.106"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <collision name="link_2_a2_hub">
      <origin xyz="0 0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.094" length="0.122"/></geometry>
    </collision>
    <collision name="link_2_beam">
      <origin xyz="0.012 0.045 0.135" rpy="0 0 0"/>
      <geometry><box size="0.152 0.102 0.27"/></geometry>
    </collision>
    <collision name="link_2_fillet">
      <origin xyz="-0.07 0.045 0.2425" rpy="0 0 0"/>
      <geometry><box size="0.012 0.102 0.055"/></geometry>
    </collision>
    <collision name="link_2_a3_hub">
      <origin xyz="0 0.027 0.27" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.082" length="0.106"/></geometry>
    </collision>
  </link>

  <!-- A3: -209 .. +55 deg, 375 deg/s -->
  <joint name="elbow_pitch" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 -0.0055 0.27" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.6477381366681487" upper="0.9599310885968813" effort="80" velocity="6.545"/>
  </joint>

  <!-- elbow housing (A3 hub and the A4 motor/gear housing) -->
  <link name="link_3">
    <inertial>
      <origin xyz="-0.00192 -0.079 0.046078" rpy="0 0 0"/>
      <mass value="4.4"/>
      <inertia ixx="0.0215623" ixy="0" ixz="0.000218978" iyy="0.0264796" iyz="0" izz="0.0232242"/>
    </inertial>
    <visual name="link_3_a3_hub">
      <origin xyz="0 -0.079 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.076" length="0.158"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_3_housing">
      <origin xyz="-0.003 -0.079 0.072" rpy="0 0 0"/>
      <geometry><box size="0.224 0.158 0.144"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <collision name="link_3_a3_hub">
      <origin xyz="0 -0.079 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.076" length="0.158"/></geometry>
    </collision>
    <collision name="link_3_housing">
      <origin xyz="-0.003 -0.079 0.072" rpy="0 0 0"/>
      <geometry><box size="0.224 0.158 0.144"/></geometry>
    </collision>
  </link>

  <!-- A4: -190 .. +190 deg, 410 deg/s -->
  <joint name="elbow_roll" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.106 -0.068 0.09" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.3161255787892263" upper="3.3161255787892263" effort="25" velocity="7.1558"/>
  </joint>

  <!-- forearm: body with the A4 spigot, a rounded nose, and two fork arms (|y| > 29 mm) whose rounded ends are centred on the A5 axis (x = 0.187); link_5 turns in the slot between them (the right arm's end also covers a bearing boss that reaches y = -0.019) -->
  <link name="link_4">
    <inertial>
      <origin xyz="0.090389 -0.000894 0.00259" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.00525665" ixy="0.000544688" ixz="0.000214234" iyy="0.00843467" iyz="-3.47762e-05" izz="0.00985067"/>
    </inertial>
    <visual name="link_4_a4_spigot">
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.026" length="0.02"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_4_body">
      <origin xyz="0.051 0.0055 0.006" rpy="0 0 0"/>
      <geometry><box size="0.102 0.147 0.114"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_4_nose">
      <origin xyz="0.087 -0.0035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.057" length="0.113"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_4_fork_left">
      <origin xyz="0.1385 0.041 0" rpy="0 0 0"/>
      <geometry><box size="0.097 0.024 0.102"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_4_fork_right">
      <origin xyz="0.1385 -0.0445 0" rpy="0 0 0"/>
      <geometry><box size="0.097 0.031 0.102"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_4_fork_left_end">
      <origin xyz="0.187 0.041 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.024"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_4_fork_right_end">
      <origin xyz="0.187 -0.0395 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.041"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <collision name="link_4_a4_spigot">
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.026" length="0.02"/></geometry>
    </collision>
    <collision name="link_4_body">
      <origin xyz="0.051 0.0055 0.006" rpy="0 0 0"/>
      <geometry><box size="0.102 0.147 0.114"/></geometry>
    </collision>
    <collision name="link_4_nose">
      <origin xyz="0.087 -0.0035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.057" length="0.113"/></geometry>
    </collision>
    <collision name="link_4_fork_left">
      <origin xyz="0.1385 0.041 0" rpy="0 0 0"/>
      <geometry><box size="0.097 0.024 0.102"/></geometry>
    </collision>
    <collision name="link_4_fork_right">
      <origin xyz="0.1385 -0.0445 0" rpy="0 0 0"/>
      <geometry><box size="0.097 0.031 0.102"/></geometry>
    </collision>
    <collision name="link_4_fork_left_end">
      <origin xyz="0.187 0.041 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.024"/></geometry>
    </collision>
    <collision name="link_4_fork_right_end">
      <origin xyz="0.187 -0.0395 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.041"/></geometry>
    </collision>
  </link>

  <!-- A5: -120 .. +120 deg, 410 deg/s -->
  <joint name="wrist_pitch" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.187 -0.029 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="25" velocity="7.1558"/>
  </joint>

  <!-- wrist: A5 hub (58 mm wide, centred on the arm plane y = 0) and the nose that carries A6 -->
  <link name="link_5">
    <inertial>
      <origin xyz="0.011129 0.029 0" rpy="0 0 0"/>
      <mass value="0.33"/>
      <inertia ixx="0.00023982" ixy="0" ixz="0" iyy="0.000313076" iyz="0" izz="0.000258275"/>
    </inertial>
    <visual name="link_5_a5_hub">
      <origin xyz="0 0.029 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.041" length="0.058"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <visual name="link_5_nose">
      <origin xyz="0.026 0.029 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.058 0.076"/></geometry>
      <material name="kuka_orange"/>
    </visual>
    <collision name="link_5_a5_hub">
      <origin xyz="0 0.029 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.041" length="0.058"/></geometry>
    </collision>
    <collision name="link_5_nose">
      <origin xyz="0.026 0.029 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.058 0.076"/></geometry>
    </collision>
  </link>

  <!-- A6: -358 .. +358 deg, 660 deg/s -->
  <joint name="wrist_roll" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.052 0.029 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.2482787221397" upper="6.2482787221397" effort="12" velocity="11.5192"/>
  </joint>

  <!-- tool flange disc (65 mm across; radius 33 mm here), from the face of link_5 (x = 0) to the flange face (x = 0.028); its 10 mm long, 30 mm diameter spigot (x = -0.010 .. 0) sits inside link_5's nose box at every A6 angle -->
  <link name="link_6">
    <inertial>
      <origin xyz="0.014 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="3.8115e-05" ixy="0" ixz="0" iyy="2.36308e-05" iyz="0" izz="2.36308e-05"/>
    </inertial>
    <visual name="link_6_flange_disc">
      <origin xyz="0.014 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.033" length="0.028"/></geometry>
      <material name="kuka_grey"/>
    </visual>
    <collision name="link_6_flange_disc">
      <origin xyz="0.014 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.033" length="0.028"/></geometry>
    </collision>
  </link>

  <!-- Flange face. The outer face of the real flange is 0.028 m past the A6 joint origin
       (the a-price palm mesh, in the link_6 frame, spans x = -0.010 .. 0.028), so at q = 0 the
       face is at x = 0.075 + 0.106 + 0.187 + 0.052 + 0.028 = 0.448 m, z = 0.203 + 0.13 +
       0.27 + 0.09 = 0.693 m, i.e. 80 mm past the A5 axis. rpy (0, pi/2, 0) turns the frame so
       that its +z is link_6's +x (out of the face) and its +x is link_6's -z. -->
  <joint name="flange_joint" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0.028 0 0" rpy="0 -1.5707963267948966 0"/>
  </joint>

  <link name="flange"/>

</robot>
