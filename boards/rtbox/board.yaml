# A real RT box: the same Panda-like arm and flange payloads as boards/sim, driven over eight
# classical SocketCAN interfaces of a PREEMPT_RT PC (one per joint, can2 for the ATI Net F/T;
# classic CiA 301), an Intel RealSense D435i on V4L2, and the RT thread on the
# isolated CPU 3 (kernel command line in deploy/docs/rt-box.md; the systemd unit pins
# ius-control there). The URDF is the sim one until the arm's own identified model replaces it.
name: rtbox
description: PREEMPT_RT box, SocketCAN can0-can7 (one per joint, can2 F/T), ATI Mini45, D435i on V4L2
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
  # Classic CiA 301 on every bus (PDOs of at most 8 bytes): per drive and 1 kHz cycle, RPDO1
  # (4 B), TPDO1 (8 B) and TPDO2 (4 B) take 325 us of worst-case wire time at 1 Mbit/s, the SYNC
  # 55 us: two drives on one bus would need 71.8%, over the 70% limit, so each drive has its own
  # bus (38.6%) and the F/T sensor too (33.5%): the box needs 8 classical CAN channels (e.g. two
  # 4-channel SocketCAN PCIe cards), can2 stays the F/T's. Each: `ip link set canN type can
  # bitrate 1000000 restart-ms 100` (deploy/docs/rt-box.md). `ius-control --check` prints it.
  - {name: arm_a, driver: socketcan, interface: can0, bitrate: 1000000}
  - {name: arm_b, driver: socketcan, interface: can1, bitrate: 1000000}
  - {name: ft, driver: socketcan, interface: can2, bitrate: 1000000}
  - {name: arm_c, driver: socketcan, interface: can3, bitrate: 1000000}
  - {name: arm_d, driver: socketcan, interface: can4, bitrate: 1000000}
  - {name: arm_e, driver: socketcan, interface: can5, bitrate: 1000000}
  - {name: arm_f, driver: socketcan, interface: can6, bitrate: 1000000}
  - {name: arm_g, driver: socketcan, interface: can7, bitrate: 1000000}

drives:
  # vendor_id / product_code: the identity 0x1018 each node must report. These are the
  # emulator's: replace them with the drives' own (their EDS, [DeviceInfo] VendorNumber and
  # ProductNumber) at commissioning; until then the master refuses the real drives, naming the
  # values they report.
  - {joint: panda_joint1, bus: arm_a, node_id: 1, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870, vendor_id: 0x49555300, product_code: 0x00000402}
  - {joint: panda_joint2, bus: arm_b, node_id: 2, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870, vendor_id: 0x49555300, product_code: 0x00000402}
  - {joint: panda_joint3, bus: arm_c, node_id: 3, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870, vendor_id: 0x49555300, product_code: 0x00000402}
  - {joint: panda_joint4, bus: arm_d, node_id: 4, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 870, vendor_id: 0x49555300, product_code: 0x00000402}
  - {joint: panda_joint5, bus: arm_e, node_id: 5, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 120, vendor_id: 0x49555300, product_code: 0x00000402}
  - {joint: panda_joint6, bus: arm_f, node_id: 6, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 120, vendor_id: 0x49555300, product_code: 0x00000402}
  - {joint: panda_joint7, bus: arm_g, node_id: 7, gear_ratio: 100, encoder_counts_per_rev: 16384, rated_torque_mnm: 120, vendor_id: 0x49555300, product_code: 0x00000402}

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
    distortion: [0, 0, 0, 0, 0]   # k1 k2 p1 p2 k3 (OpenCV): D435 depth is rectified; set from the calibration
  markers:
    dictionary: DICT_4X4_50
    size_m: 0.04
    ids: [0, 1, 2, 3]           # 3 or more; any 3 seen once localise
    detector: {corner_refinement: subpix, refinement_window_px: 4, adaptive_window_min_px: 3,
               adaptive_window_max_px: 23, adaptive_window_step_px: 10,
               min_marker_perimeter_rate: 0.03, max_corner_residual_m: 0.0015,
               min_depth_pixels: 50}  # fewer valid depth pixels: the marker's PnP pose is used


# Ultrasound: the GE 12L-RS on a GE LOGIQ e; its video output through a USB/HDMI capture device
# (uvcvideo). Crop and spacing for a 5 cm depth preset: measure them on the machine's calibrated
# ruler after any preset change.
ultrasound:
  source: v4l2
  probe:
    model: GE 12L-RS
    aperture_m: 0.038
    lines: 128
    depth_m: 0.05
    centre_frequency_hz: 10.0e6
    image_to_probe: {xyz: [-0.018852, 0, 0], rpy: [1.5707963, 0, 0]}
  display:
    width: 128
    height: 512
  grabber:
    device: /dev/video6
    width: 1920
    height: 1080
    pixel_format: YUYV
    fps: 30
    crop: {x: 660, y: 140, width: 600, height: 790}   # the B-mode sector of the LOGIQ e screen
    spacing_m: [6.33e-5, 6.33e-5]                     # 38 mm over 600 px
  confidence: {alpha: 2.0, beta: 90, gamma: 0.05, downsample: 2, tolerance: 1.0e-4, max_iterations: 400, central_fraction: 0.5}
  contact: {confidence_threshold: 0.976, step_m: 2.5e-4, frame_period_s: 0.05, max_depth_m: 0.006, force_max_n: 2.0}
