# A real RT box: the same Panda-like arm and flange payloads as boards/sim, driven over three
# SocketCAN interfaces of a PREEMPT_RT PC (can0 and can1: CAN FD for the joints, can2: classical
# CAN for the ATI Net F/T), an Intel RealSense D435i on V4L2, and the RT thread on the
# isolated CPU 3 (kernel command line in deploy/docs/rt-box.md; the systemd unit pins
# ius-control there). The URDF is the sim one until the arm's own identified model replaces it.
name: rtbox
description: PREEMPT_RT box, SocketCAN can0/can1 (FD) + can2 (F/T), ATI Mini45, D435i on V4L2
simulated: false

robot:
  urdf: ../sim/panda.urdf
  base_link: panda_link0
  flange_link: panda_link8
  gravity: [0, 0, -9.81]
  frames:                       # on the flange; xyz in m, rpy in rad
    ft_sensor: {xyz: [0, 0, 0.016], rpy: [0, 0, 0]}          # ATI Mini45 measuring frame
    probe_tcp: {xyz: [0, 0, 0.176], rpy: [0, 0, 0]}          # centre of the transducer face, z out of it
    camera:    {xyz: [0.075, 0, 0.045], rpy: [0, 0, 0]}      # optical frame: z along the view
  payloads:                     # mass, CoM on the flange, inertia about the CoM (ixx iyy izz ixy ixz iyz)
    - {name: ft_sensor, mass_kg: 0.092, com_m: [0, 0, 0.008], inertia: [2.5e-5, 2.5e-5, 4.0e-5, 0, 0, 0]}
    - {name: probe,     mass_kg: 0.350, com_m: [0, 0, 0.100], inertia: [6.0e-4, 5.0e-4, 1.5e-4, 0, 0, 0], on_ft_sensor: true}
    - {name: camera,    mass_kg: 0.120, com_m: [0.075, 0, 0.030], inertia: [1.2e-4, 2.0e-5, 1.2e-4, 0, 0, 0]}

control:
  rate_hz: 1000
  rt_cpu: 3            # isolcpus=3 nohz_full=3 rcu_nocbs=3 irqaffinity=0-2
  rt_priority: 80      # below the CAN IRQ threads (raise them to 90: deploy/docs/rt-box.md)

gains:
  surface:
    stiffness: [800, 800, 600, 30, 30, 10]   # s1, s2, d (N/m); eps (Nm/rad)
    damping_ratio: 0.8
  joint:
    stiffness: [600, 600, 600, 600, 250, 150, 50]
    damping_ratio: 0.8
  nullspace:
    stiffness: 10
    damping: 2
    posture: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  gravity_comp_damping: [3, 3, 3, 3, 1, 1, 0.5]
  friction_compensation:        # feed-forward of the identified model (Gaz et al. 2019)
    fraction: 0.8
    phi1: [0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489]
    phi2: [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336]
    phi3: [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526]

limits:
  joints:
    position_min: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    position_max: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    velocity_max: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
    torque_max: [87, 87, 87, 87, 12, 12, 12]
    braking_decel: [7.5, 3.75, 5, 6.25, 7.5, 10, 10]   # half the Panda's joint acceleration limits
    torque_rate_max_nm_per_s: 1000                       # as libfranka
  force:
    # Brain tissue: retractor pressure <= ~20 mmHg (0.27 N/cm^2) for 15 min avoided damage
    # (Rosenorn & Diemer 1985); over a probe face of a few cm^2 that is ~1 N sustained.
    contact_warn_n: 2.0
    contact_limit_n: 3.0
    total_limit_n: 5.0
  probe_speed_max_m_s: 0.05
  workspace: {min: [-0.2, -0.8, 0.0], max: [1.0, 0.8, 1.3]}
  keep_out_plane: {point: [0, 0, 0], normal: [0, 0, 1], margin_m: 0.01}   # the table top
  penetration_max_m: 0.012
  orientation_max_deg: 20
  input_age: {joints_s: 0.003, ft_s: 0.005, command_s: 0.5}
  overrun_cycles_max: 3
  retreat_distance_m: 0.01
  stop1_duration_s: 0.3

scan:                           # how a mesh becomes the scanning surface; rho_d limits
  orientation_smoothing_m: 0.006  # normals averaged over ~half the 12 mm probe face width
  chart_focus_radius_m: 0.04      # undistorted chart within 4 cm of the scan centre
  chart_s1_direction: [1, 0, 0]   # s1 along the base x axis (projected on the surface)
  tangent: {velocity: 0.01, acceleration: 0.05, jerk: 0.5}    # (s1, s2): m/s, m/s^2, m/s^3
  normal: {velocity: 0.005, acceleration: 0.02, jerk: 0.2}    # d
  rotation: {velocity: 0.5, acceleration: 1.0, jerk: 10.0}    # psi: rad/s, rad/s^2, rad/s^3

buses:
  # 1 kHz CST needs ~113 us of wire time per drive on CAN FD (1 Mbit/s arbitration, 5 Mbit/s
  # data) against ~325 us on classical CAN: two FD buses carry the arm, the F/T sensor (classical,
  # as the Net F/T speaks it) has its own. Worst-case loads: arm_a 52%, arm_b 40%, ft 34%.
  # On the box: SocketCAN can0/can1 (CAN FD, `ip link set canN type can bitrate 1000000 dbitrate
  # 5000000 fd on restart-ms 100`) and can2 (classical, `bitrate 1000000 restart-ms 100`).
  - {name: arm_a, driver: socketcan, interface: can0, bitrate: 1000000, fd: true, data_bitrate: 5000000}
  - {name: arm_b, driver: socketcan, interface: can1, bitrate: 1000000, fd: true, data_bitrate: 5000000}
  - {name: ft, driver: socketcan, interface: can2, bitrate: 1000000}

drives:
  - {joint: panda_joint1, bus: arm_a, node_id: 1, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870}
  - {joint: panda_joint2, bus: arm_a, node_id: 2, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870}
  - {joint: panda_joint3, bus: arm_a, node_id: 3, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870}
  - {joint: panda_joint4, bus: arm_a, node_id: 4, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870}
  - {joint: panda_joint5, bus: arm_b, node_id: 5, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 120}
  - {joint: panda_joint6, bus: arm_b, node_id: 6, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 120}
  - {joint: panda_joint7, bus: arm_b, node_id: 7, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 120}

sensors:
  ft:
    model: ati_netft_can
    bus: ft
    base_id: 0x020            # replies on 0x025 and 0x026: clear of every CANopen service
    counts_per_force: 200     # Mini45: 145 N range in int16 counts
    counts_per_torque: 4000
    force_range_n: 145
    torque_range_nm: 5
    rate_hz: 1000
  camera:                   # RealSense D435i through the kernel's uvcvideo (V4L2)
    source: v4l2
    color_device: /dev/video4 # udev may renumber: pin with a rule (deploy/docs/rt-box.md)
    depth_device: /dev/video0
    width: 640
    height: 480
    fx: 386
    fy: 386
    cx: 321
    cy: 251
    depth_unit_m: 0.001
    min_range_m: 0.16
    max_range_m: 3.0
  markers: {dictionary: DICT_4X4_50, size_m: 0.04, ids: [0, 1, 2, 3]}

