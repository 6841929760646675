# Test profile for offset_arms.urdf (non-SRS arms: the numeric IK must be selected).
name: offset_arms
arms:
  left:
    base_link: left_base
    tip_link: left_flange
    tcp_offset: {xyz: [0, 0, 0.05]}
    hand: {size: [0.06, 0.1, 0.08]}
  right:
    base_link: right_base
    tip_link: right_flange
    tcp_offset: {xyz: [0, 0, 0.05], rpy: [0, 0, 0.785398]}
    hand: {size: [0.06, 0.1, 0.08], xyz: [0, 0, -0.02]}
