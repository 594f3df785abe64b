# Masses, centres of mass and inertias of the iiwa 14's links and its joints' efforts, for
# the test of robot.dynamics: kuka_lbr_iiwa_support's URDF gives no <inertial> and
# effort="0". The efforts are the LBR iiwa 14 R820's maximum torques (data sheet); the
# link numbers are rough estimates of ours (cylinders of the links' size and weight),
# not the maker's.
source: estimates for the test; efforts from the data sheet
links:
  link_1: {mass: 4.0, com: [0, -0.03, 0.12], inertia: [0.10, 0.09, 0.02, 0, 0, 0]}
  link_2: {mass: 4.0, com: [0.0003, 0.059, 0.042], inertia: [0.05, 0.018, 0.044, 0, 0, 0]}
  link_3: {mass: 3.0, com: [0, 0.03, 0.13], inertia: [0.08, 0.075, 0.01, 0, 0, 0]}
  link_4: {mass: 2.7, com: [0, 0.067, 0.034], inertia: [0.03, 0.01, 0.029, 0, 0, 0]}
  link_5: {mass: 1.7, com: [0.0001, 0.021, 0.076], inertia: [0.02, 0.018, 0.005, 0, 0, 0]}
  link_6: {mass: 1.8, com: [0, 0.0006, 0.0004], inertia: [0.005, 0.0036, 0.0047, 0, 0, 0]}
  link_7: {mass: 0.3, com: [0, 0, 0.02], inertia: [0.001, 0.001, 0.001, 0, 0, 0]}
joints:
  joint_a1: {effort: 320}
  joint_a2: {effort: 320}
  joint_a3: {effort: 176}
  joint_a4: {effort: 176}
  joint_a5: {effort: 110}
  joint_a6: {effort: 40}
  joint_a7: {effort: 40}
