# The paper's phantom, described once: gelatine (water:glycerine:gelatine 45:45:10 wt%) cast in
# the brain-shaped mould (geometry::BrainDome with these parameters: the plant's contact surface
# and perception's reference), standing on the table, with olives, grapes, blueberries and
# screws inside as echogenic features. Read by board_ultrasound.cpp; ultrasound::Phantom gives
# the simulator and the tests their ground truth (which inclusion a point is in, masks).
#
# Frame: the dome's own (z up, the dome on z = 0, long axis along x); base_T_phantom places it
# in the robot base frame where the simulator's work cell has it (sim::defaultBaseTPhantom()).
# Acoustic values: gelatine's speed of sound 1540 m/s and a lower attenuation than soft tissue
# (0.5 dB/(cm MHz)) as REFERENCES gives them; the 45 % glycerine raises both in reality, so
# measure them on a cast phantom and change them here. Reflections come from the impedance
# (density x speed) steps; echogenicity is the backscatter intensity relative to gelatine.
name: gelatine brain phantom
base_T_phantom: {xyz: [0.5, 0, 0], rpy: [0, 0, 0]}
body: {shape: brain_dome, material: gelatine, length_m: 0.16, width_m: 0.13, height_m: 0.06,
       cap_cut: 0.3, sulcus_depth_m: 0.003, gyrus_wavelength_m: 0.022, seed: 1}
support: table
materials:
  - {name: gelatine,  echogenicity: 1.0,  attenuation_db_per_cm_mhz: 0.2, speed_of_sound_m_s: 1540, density_kg_m3: 1050}
  - {name: olive,     echogenicity: 3.5,  attenuation_db_per_cm_mhz: 0.35, speed_of_sound_m_s: 1480, density_kg_m3: 950}
  - {name: grape,     echogenicity: 0.15, attenuation_db_per_cm_mhz: 0.1, speed_of_sound_m_s: 1560, density_kg_m3: 1120}
  - {name: blueberry, echogenicity: 4.0,  attenuation_db_per_cm_mhz: 0.4, speed_of_sound_m_s: 1550, density_kg_m3: 1100}
  - {name: steel,     echogenicity: 0.0,  attenuation_db_per_cm_mhz: 5.0, speed_of_sound_m_s: 5900, density_kg_m3: 7850}
  - {name: table,     echogenicity: 0.0,  attenuation_db_per_cm_mhz: 6.0, speed_of_sound_m_s: 2750, density_kg_m3: 1190}
inclusions:   # centre in the phantom frame (m); ellipsoid semi-axes / cylinder radius and length
  - {name: olive_1, kind: olive, material: olive, shape: ellipsoid, centre_m: [-0.012, 0.010, 0.040],
     rpy: [0, 0, 0.5], semi_axes_m: [0.011, 0.0085, 0.0085]}
  - {name: olive_2, kind: olive, material: olive, shape: ellipsoid, centre_m: [0.018, -0.012, 0.036],
     rpy: [0, 0.3, -0.5], semi_axes_m: [0.010, 0.0075, 0.0075]}
  - {name: grape_1, kind: grape, material: grape, shape: ellipsoid, centre_m: [0.020, 0.018, 0.038],
     rpy: [0, 0, 1.0], semi_axes_m: [0.010, 0.008, 0.008]}
  - {name: grape_2, kind: grape, material: grape, shape: ellipsoid, centre_m: [-0.022, -0.018, 0.036],
     rpy: [0.2, 0, 0], semi_axes_m: [0.009, 0.0085, 0.0085]}
  - {name: blueberry_1, kind: blueberry, material: blueberry, shape: ellipsoid, centre_m: [0.004, -0.002, 0.046],
     semi_axes_m: [0.0055, 0.0055, 0.0048]}
  - {name: blueberry_2, kind: blueberry, material: blueberry, shape: ellipsoid, centre_m: [-0.005, 0.026, 0.042],
     semi_axes_m: [0.005, 0.005, 0.0045]}
  - {name: blueberry_3, kind: blueberry, material: blueberry, shape: ellipsoid, centre_m: [0.005, -0.029, 0.043],
     semi_axes_m: [0.005, 0.005, 0.0045]}
  - {name: screw_1, kind: screw, material: steel, shape: cylinder, centre_m: [0.036, 0.0, 0.040],
     rpy: [1.5707963, 0, 0], radius_m: 0.002, length_m: 0.016}     # M4 x 16, axis along y
  - {name: screw_2, kind: screw, material: steel, shape: cylinder, centre_m: [-0.036, 0.006, 0.036],
     rpy: [0, 1.5707963, 0], radius_m: 0.002, length_m: 0.016}     # axis along x
