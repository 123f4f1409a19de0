# hrom: Husky Carbon on a narrow beam, the default walk.
# Units are SI and radians throughout. Every number says where it came from:
#   [paper]  the HROM paper (docs/model.md)  [notes]  derived from paper and lab: docs/model.md §13
#   [lab]    the lab's public HROM code (2020) [est]    our estimate, reason given
# Any key can be overridden on the command line: hrom-walk --set ground.stiffness=6000

body:
  mass: 4.4                       # kg [lab]; the lab also names 2.23 kg as a real-robot estimate
  inertia: [0.029, 0.073, 0.073]  # kg m^2 about the CoM, body axes: diagonal, or a 3x3 list.
                                  # [notes] a 0.4 x 0.2 x 0.2 m box of 4.4 kg (see husky_carbon_lab_inertia.yaml)
  gravity: 9.81                   # m/s^2, along world -z

legs:
  # Hip positions from the CoM in body axes, m, order FR, HR, FL, HL [lab]
  hip_positions: [[0.197, -0.045, 0.0], [-0.197, -0.045, 0.0], [0.197, 0.045, 0.0], [-0.197, 0.045, 0.0]]
  nominal_length: 0.47            # m, hip-to-foot when standing [notes: h = 0.47 m]
  length_min: 0.20                # m, shortest leg the IK accepts [est]
  length_max: 0.60                # m, longest leg the IK accepts [notes: 0.5 to 0.6]
  phi_max: 1.2                    # rad, |hip sagittal swing| limit [est]
  gamma_max: 0.8                  # rad, |hip frontal swing| limit [est]

ground:
  stiffness: 8000.0               # N/m [paper]
  damping: 250.0                  # N s/m [paper]
  mu_coulomb: 0.5                 # - [paper]
  mu_static: 0.6                  # - [paper]
  mu_viscous: 0.8                 # N s/m [paper]
  stribeck_velocity: 0.01         # m/s [paper]
  smoothing: 0.01                 # m/s, eps of the smooth sign tanh(v/eps) [est: = stribeck_velocity]

terrain:
  type: beam                      # flat | beam | none (free flight)
  width: 0.10                     # m, beam width (across y; the beam runs along world x, centred on y = 0) [est: robot ~0.46 m wide]
  height: 0.0                     # m, surface height in the world

thrusters:
  # EDF positions from the CoM in body axes, m, order FR, HR, FL, HL [notes: near the torso corners]
  positions: [[0.2, -0.1, 0.0], [-0.2, -0.1, 0.0], [0.2, 0.1, 0.0], [-0.2, 0.1, 0.0]]
  max_force: 19.6                 # N per EDF [paper: about 8 kgf for all four]
  torque_coefficient: 0.015       # N m per N of thrust, reaction torque about body z [notes: 0.01 to 0.02]
  spin: [1, -1, -1, 1]            # spin direction of each EDF (+1 / -1), diagonal pairs alike [est]

init:
  position: [0.0, 0.0, 0.46865]   # m, CoM; standing at nominal_length with m g / (4 k) penetration
  euler: [0.0, 0.0, 0.0]          # rad, yaw, pitch, roll
  velocity: [0.0, 0.0, 0.0]       # m/s, world axes
  omega: [0.0, 0.0, 0.0]          # rad/s, body axes
  # (phi rad, gamma rad, l m) per leg, FR, HR, FL, HL: straight down at hip width
  legs: [[0.0, 0.0, 0.47], [0.0, 0.0, 0.47], [0.0, 0.0, 0.47], [0.0, 0.0, 0.47]]

gait:
  velocity: 0.1                   # m/s, forward velocity reference [paper: about 0.1 m/s]
  swing_time: 0.30                # s, one diagonal pair's swing [notes]
  pause_time: 0.075               # s, all four feet down after each swing [notes]
  step_height: 0.05               # m [notes]
  lateral_clearance: 0.05         # m, how far out past the centre line the swing foot goes [notes]
  stance_width: 0.0               # m, lateral distance of left and right feet in stance (0: on the centre line)
  # Bezier control points (7 per axis) of the swing, normalized:
  #   forward:  fraction of the step, 0 at lift-off, 1 at touch-down (ground-fixed)
  #   lateral:  fraction of lateral_clearance outward from the lift-off/touch-down line
  #             (1.7 at points 2 and 3 peaks at 1.0 near 40 % of the swing and is back by 80 %)
  #   vertical: fraction of step_height (1.28 in the middle three gives a peak of 1.0)
  swing_forward: [0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0]
  swing_lateral: [0.0, 0.0, 1.7, 1.7, 0.0, 0.0, 0.0]
  swing_vertical: [0.0, 0.0, 1.28, 1.28, 1.28, 0.0, 0.0]

joints:
  kp: 1562500.0                   # 1/s^2, joint tracking stiffness, (kd/2)^2 [lab]
  kd: 2500.0                      # 1/s, joint tracking damping [lab]

pd:
  kp: [50.0, 20.0, 0.5]           # N m/rad, roll, pitch, yaw [notes]
  kd: [7.0, 2.0, 0.05]            # N m s/rad, roll, pitch, yaw [notes]
  lift_share: 0.25                # share of the weight m g carried by the EDFs [notes: above ~0.1 needed]

sim:
  dt: 1.0e-4                      # s, RK4 step [notes]
  duration: 3.5                   # s [paper]
  control_rate: 1000.0            # Hz, thrust controller rate [notes]
  output_rate: 200.0              # Hz, CSV rows per second

fall:
  min_height: 0.25                # m, CoM above the surface below which the walk has fallen
  max_roll: 0.7854                # rad (45 deg)
  max_pitch: 0.7854               # rad (45 deg)
