# The simulated board: the default for every process. A Panda-like 7-DoF arm (published
# kinematics and limits, Gaz et al. 2019 identified dynamics) with an F/T sensor, a linear
# ultrasound probe and an RGB-D camera on the flange, on virtual CAN buses.
name: sim
description: Simulated Panda-like arm on virtual CAN buses, brain phantom on the table
simulated: true

robot:
  urdf: panda.urdf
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
  rt_cpu: 1
  rt_priority: 80

gains:
  surface:
    # d at 1500 N/m: the joint friction the feed-forward leaves (it runs on the setpoint's joint
    # velocity, not the arm's self-motion) pushes about 68 N s/m x the probe's vertical speed;
    # at 600 N/m that was 0.6 mm of |d - d_eq| in ius run, at 1500 N/m 0.3 mm. eps at 80 Nm/rad:
    # the probe against its own field in ius run 1.0 deg RMS (40: 1.9, 60: 1.3); over the
    # face-averaged field the real cortex cap's one-cycle torque step stays 1.6x the plane's
    # (tests/sim cortex; over the 14 mm Gaussian 60 gave 2.1x, past the bound of 2x).
    stiffness: [800, 800, 1500, 80, 80, 10]   # s1, s2, d (N/m); eps (Nm/rad)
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
    fraction: 0.8               # less than 1: the identification is never exact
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
  # Away from the phantom the probe may move faster (speed and separation, ISO 10218-1's reduced
  # speed 0.25 m/s as the ceiling): the box holds the dome (phantom.yaml: 160 x 130 x 60 mm at
  # x = 0.5 m) with 10 mm to spare; within clearance_m of it the 0.05 m/s above holds. A
  # category-1 stop at the edge at 0.15 m/s ends within 0.15 x 0.3 = 45 mm < 50 mm.
  free_space: {probe_speed_max_m_s: 0.15, tissue_box: {min: [0.41, -0.075, 0.0], max: [0.59, 0.075, 0.07]},
               clearance_m: 0.05}
  workspace: {min: [-0.2, -0.8, 0.0], max: [1.0, 0.8, 1.3]}
  keep_out_plane: {point: [0, 0, 0], normal: [0, 0, 1], margin_m: 0.01}   # the table top
  penetration_max_m: 0.012
  orientation_max_deg: 20
  input_age: {joints_s: 0.003, ft_s: 0.005, command_s: 0.5}
  overrun_cycles_max: 3
  retreat_distance_m: 0.01
  stop1_duration_s: 0.3

scan:                           # how a mesh becomes the scanning surface; rho_d limits
  orientation_smoothing_m: 0.003  # a light Gaussian under the face average below (ius run's
                                  # normal error at eps 40: 0 mm 2.30 deg, 3 mm 2.32, 6 mm 2.71,
                                  # 14 mm 3.09; the Gaussian alone at 14 mm 3.04)
  chart_focus_radius_m: 0.04      # undistorted chart within 4 cm of the scan centre
  chart_s1_direction: [1, 0, 0]   # s1 along the base x axis (projected on the surface)
  weld_tolerance_m: 1.0e-5        # ingest welds vertices closer than this (an unwelded STL)
  region_radius_m: 0.15           # the scan region: within 15 cm of the chart origin ...
  region_max_angle_deg: 90        # ... facing up (a closed or multi-sheet mesh is cut to it)
  smooth_max_edge_m: 0.003        # Loop-subdivide a coarser mesh until its mean edge is below
  envelope_bridge_radius_m: 0     # > 0: scan the envelope a probe face rests on (real cortex: 0.006)
  # The orientation field: the normals averaged over the probe's 40 x 12 mm face (orientation_
  # field.hpp, model `area`: a box over the chart, 11 ms for 80k triangles at ingest), its
  # array along base x as ius run holds the probe. `resting` (closest points of a face resting on
  # the crowns) takes 30 s there and, at eps 60, is unstable over the real cortex cap.
  orientation_face_length_m: 0.04
  orientation_face_model: area
  orientation_face_width_m: 0.012
  orientation_face_length_direction: [1, 0, 0]
  orientation_face_depth_m: 0.001
  tangent: {velocity: 0.01, acceleration: 0.05, jerk: 0.5}    # (s1, s2): m/s, m/s^2, m/s^3
  normal: {velocity: 0.005, acceleration: 0.02, jerk: 0.2}    # d
  rotation: {velocity: 0.5, acceleration: 1.0, jerk: 10.0}    # psi: rad/s, rad/s^2, rad/s^3
  # The procedure's scan (ius run): the region on the chart (the chart origin is the mesh's top,
  # s1 along base x), covered by lines along s2 (the probe's 38 mm array across them) at 10 mm/s:
  # 66 x 90 mm over the phantom's inclusions (the mesh top is 4 mm off their centre), three lines
  # 22 mm apart: 40 % overlap, as a flat 38 mm array couples over only its middle on the dome.
  pattern: {region: "rect:-0.030,-0.045,0.036,0.045", kind: coverage, overlap: 0.4, speed_m_s: 0.01,
            approach_height_m: 0.004, retract_height_m: 0.02, press_m: 0.0015}

buses:
  # Classic CiA 301 on every bus (PDOs of at most 8 bytes): per drive and 1 kHz cycle, RPDO1
  # (4 B), TPDO1 (8 B) and TPDO2 (4 B) take 325 us of worst-case wire time at 1 Mbit/s, the SYNC
  # 55 us: two drives on one bus would need 71.8%, over the 70% limit, so each drive has its own
  # bus (38.6%) and the F/T sensor too (33.5%). `ius-control --check` prints the schedule.
  - {name: arm_a, driver: virtual, interface: ius-arm-a, bitrate: 1000000}
  - {name: arm_b, driver: virtual, interface: ius-arm-b, bitrate: 1000000}
  - {name: ft, driver: virtual, interface: ius-ft, bitrate: 1000000}
  - {name: arm_c, driver: virtual, interface: ius-arm-c, bitrate: 1000000}
  - {name: arm_d, driver: virtual, interface: ius-arm-d, bitrate: 1000000}
  - {name: arm_e, driver: virtual, interface: ius-arm-e, bitrate: 1000000}
  - {name: arm_f, driver: virtual, interface: ius-arm-f, bitrate: 1000000}
  - {name: arm_g, driver: virtual, interface: ius-arm-g, bitrate: 1000000}

drives:
  # vendor_id / product_code: the identity 0x1018 each node must report (the emulated drive's;
  # 0x49555300 is no CiA-assigned vendor, so no real drive matches it by accident).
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
  camera:
    source: sim
    width: 640
    height: 480
    fx: 386
    fy: 386
    cx: 321
    cy: 251
    depth_unit_m: 0.001
    min_range_m: 0.16
    max_range_m: 3.0
    distortion: [0, 0, 0, 0, 0]   # k1 k2 p1 p2 k3 (OpenCV); the sim camera is an ideal pinhole
  markers:
    dictionary: DICT_4X4_50
    size_m: 0.04
    ids: [0, 1, 2, 3]           # 3 or more; any 3 seen once localise
    detector: {corner_refinement: subpix, refinement_window_px: 4, adaptive_window_min_px: 3,
               adaptive_window_max_px: 23, adaptive_window_step_px: 10,
               min_marker_perimeter_rate: 0.03, max_corner_residual_m: 0.0015,
               min_depth_pixels: 50}  # fewer valid depth pixels: the marker's PnP pose is used

# The simulated plant (src/sim/plant): what MuJoCo adds to the bare URDF.
plant:
  timestep_s: 0.0005            # two MuJoCo steps per 1 kHz control cycle
  seed: 1
  friction:                     # Gaz et al. 2019 identified joint friction (sigmoid model)
    phi1: [0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489]
    phi2: [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336]
    phi3: [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526]
  noise:                        # 1-sigma white noise on each reading
    joint_position_rad: 1.0e-5
    joint_velocity_rad_s: 5.0e-4
    force_n: 0.02               # about a third of the Mini45's 1/16 N resolution step
    torque_nm: 2.5e-4
  tissue:                       # 10 wt% gelatine phantom: Winkler foundation under the probe face
    winkler_modulus_n_per_m3: 6.25e5   # x 12 mm x 40 mm face = 300 N/m at full contact
    damping_n_s_per_m3: 6.25e3         # 3 N s/m at full contact (time constant 10 ms)
    friction_coefficient: 0.1          # gel-lubricated
    friction_slip_speed_m_s: 1.0e-3
    face_length_m: 0.040               # along probe_tcp x (transducer array)
    face_width_m: 0.012                # along probe_tcp y (elevation)
    samples_length: 20
    samples_width: 6

# Ultrasound (src/ultrasound): a GE 12L-RS-like linear probe imaging the phantom of phantom.yaml
# (the paper's gelatine brain phantom with olives, grapes, blueberries and screws) through the
# convolution B-mode simulator.
ultrasound:
  source: sim
  probe:
    model: GE 12L-RS (simulated)
    aperture_m: 0.038               # field of view of the 12L-RS
    lines: 128
    depth_m: 0.05
    centre_frequency_hz: 10.0e6
    # Image frame (pixel (0,0) = first line at the face) in probe_tcp: the nominal calibration.
    image_to_probe: {xyz: [-0.018852, 0, 0], rpy: [1.5707963, 0, 0]}
  display:
    width: 128                      # one column per line: 0.297 mm
    height: 512                     # 0.098 mm per row over 5 cm
    gain_db: 0
    dynamic_range_db: 60
    tgc_db: [0, 4, 8, 12, 16, 20]   # 0..5 cm: compensates gelatine's 0.2 dB/(cm MHz) round trip
  simulation:
    seed: 12
    psf_sigma_lateral_m: 1.5e-4     # ~0.35 mm FWHM: lambda x F-number 2 at 10 MHz
    psf_sigma_axial_m: 8.0e-5       # ~0.19 mm FWHM: a 2.5-cycle pulse
    psf_sigma_elevation_m: 5.0e-4   # slice thickness ~1.2 mm FWHM
    noise_db: -45
    coupling_gap_m: 5.0e-4          # gel film an element still couples through
    reverberation_spacing_m: 7.0e-4 # lens/matching-layer round trip
  phantom: phantom.yaml
  confidence: {alpha: 2.0, beta: 90, gamma: 0.05, downsample: 2, tolerance: 1.0e-4, max_iterations: 400, central_fraction: 0.5}
  # Image-guided contact (src/ultrasound/contact): d_d goes down step_m per image until the echo
  # fraction of the central lines (1 - CE_sl / 20.72, the scan-line measure with its echo mask)
  # reaches the threshold: 0.976 is the paper's CE_sl < 0.5. It decides rather than the mean
  # central confidence, which at these settings does not separate (0.12 without contact, 0.11-0.13
  # coupled) and at settings that separate it (beta 10) loses the per-line drop and the shadow.
  # Gives up at d_d = -max_depth_m (into the undeformed surface) or at force_max_n.
  contact: {confidence_threshold: 0.976, step_m: 2.5e-4, frame_period_s: 0.05, max_depth_m: 0.006, force_max_n: 2.0}
