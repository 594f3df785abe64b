<?xml version="1.0"?>
<!--
  The manipulator of Denk, Maißer, Rothe, "Bahnsteuerung von Manipulatoren", Bild 4:
  q1 column rotation (about the world z axis), q2 shoulder, q3 elbow, q4 hand, all
  three about the axis -e_theta, so that in the arm's vertical plane (e_r, e_3)
    wrist P: r = L2 cos q2 - L3 cos(q2+q3),  zeta = L1 + L2 sin q2 - L3 sin(q2+q3)   (1.7b,c)
    tip Q  : P + L4 (cos(q2+q3+q4), sin(q2+q3+q4))
    hand   : chi = q2 + q3 + q4 - 3pi/2                                              (1.7d)
  L1 = 0.45 (column), L2 = 0.3 (upper arm), L3 = 0.2 (forearm), L4 = 0.05 (hand), metres.
  The forearm points along -x of its link frame: q3 = angle(E31, E21) + pi, as the paper
  defines it. The link "tip" is the guided frame: origin Q, z axis the hand's approach
  direction, y axis e_theta, so that R_WT = Rz(theta) Ry(pi - chi).

  Joint ranges cover the paper's D_q (0 <= q1 <= 2pi, -pi/2 <= q2 <= pi/2,
  0 <= q3 <= 2pi) and all printed configurations; q4 spans exactly 2pi, [-pi/2, 3pi/2],
  so each arm configuration has one q4 (the paper prints q4 < 0 at P7 and P8).

  Masses and inertias are plausible values for a light aluminium arm of this size, not
  data of the paper (it gives none): each link is a solid cylinder of the stated mass,
  inertia m (3 r^2 + L^2) / 12 across it (the arm links use m L^2 / 12, plus m r^2 / 4
  for the hand), m r^2 / 2 along it; r = 0.03 m, column r = 0.06 m. Column 8 kg, upper arm 3 kg, forearm 2 kg, hand (with gripper)
  0.5 kg. Velocity limits are drive ratings (2 rad/s); the paper's cell limits them to
  1 rad/s in the cell file. Efforts are the rated drive torques.

  Collision meshes (meshes/paper_arm/, from scripts/make_meshes.py) are slim shells of the
  links, kept short of the joints so that links two joints apart do not touch when the
  arm is stretched: column r = 0.06 m up to z = 0.40, upper arm and forearm 5 and 4 cm
  square, hand 3 x 5 x 3 cm ending 5 mm short of the tip Q.
-->
<robot name="paper_arm">
  <link name="base_link"/>

  <joint name="q1" type="revolute">
    <parent link="base_link"/>
    <child link="column"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="6.283185307179586" velocity="2.0" effort="60"/>
  </joint>

  <link name="column">
    <inertial>
      <origin xyz="0 0 0.225" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.14220" ixy="0" ixz="0" iyy="0.14220" iyz="0" izz="0.01440"/>
    </inertial>
    <collision>
      <geometry><mesh filename="../../meshes/paper_arm/column.stl"/></geometry>
    </collision>
  </link>

  <joint name="q2" type="revolute">
    <parent link="column"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.45" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" velocity="2.0" effort="80"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.00135" ixy="0" ixz="0" iyy="0.02250" iyz="0" izz="0.02250"/>
    </inertial>
    <collision>
      <geometry><mesh filename="../../meshes/paper_arm/upper_arm.stl"/></geometry>
    </collision>
  </link>

  <joint name="q3" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="6.283185307179586" velocity="2.0" effort="40"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="-0.1 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.00090" ixy="0" ixz="0" iyy="0.00667" iyz="0" izz="0.00667"/>
    </inertial>
    <collision>
      <geometry><mesh filename="../../meshes/paper_arm/forearm.stl"/></geometry>
    </collision>
  </link>

  <joint name="q4" type="revolute">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="-0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5707963267948966" upper="4.71238898038469" velocity="2.0" effort="10"/>
  </joint>

  <link name="hand">
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000217" iyz="0" izz="0.000217"/>
    </inertial>
    <collision>
      <geometry><mesh filename="../../meshes/paper_arm/hand.stl"/></geometry>
    </collision>
  </link>

  <joint name="tip_joint" type="fixed">
    <parent link="hand"/>
    <child link="tip"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <link name="tip"/>
</robot>
