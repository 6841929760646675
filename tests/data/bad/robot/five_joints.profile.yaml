# Robot profile of the default robot (format: docs/formats/robot_profile.md).
name: justin_torso
arms:
  left:
    base_link: left_arm_base
    tip_link: left_arm_link5
    # The TCP sits 0.10 m beyond the flange, between the fingers; z_T is the approach axis.
    tcp_offset: {xyz: [0, 0, 0.10], rpy: [0, 0, 0]}
    # A box around the hand, in the TCP frame: from the flange to 2 cm past the TCP.
    hand: {size: [0.08, 0.16, 0.12], xyz: [0, 0, -0.04], rpy: [0, 0, 0]}
  right:
    base_link: right_arm_base
    tip_link: right_arm_flange
    tcp_offset: {xyz: [0, 0, 0.10], rpy: [0, 0, 0]}
    hand: {size: [0.08, 0.16, 0.12], xyz: [0, 0, -0.04], rpy: [0, 0, 0]}
