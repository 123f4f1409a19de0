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
  phi_rate_max: 6.0               # rad/s, |phi_dot| limit of the whole-body plan [est: docs/whole_body.md]
  gamma_rate_max: 6.0             # rad/s, |gamma_dot| limit of the whole-body plan [est: docs/whole_body.md]
  length_rate_max: 1.0            # m/s, |l_dot| limit of the whole-body plan [est: docs/whole_body.md]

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
  depth: 0.15                     # m, beam: how far below its top the sides reach (a foot below the top is pushed sideways) [est]

thrusters:
  # EDF positions from the CoM in body axes, m, order FR, HR, FL, HL [notes: near the torso corners]
  positions: [[0.2, -0.1, 0.0], [-0.2, -0.1, 0.0], [0.2, 0.1, 0.0], [-0.2, 0.1, 0.0]]
  max_force: 19.6                 # N per EDF [paper: about 8 kgf for all four]
  torque_coefficient: 0.015       # N m per N of thrust, reaction torque about body z [notes: 0.01 to 0.02]
  time_constant: 0.0              # s, each EDF's force lags its command (first order); 0: at once, the paper's
                                  #   ideal fans
  max_rate: 0.0                   # N/s, largest rate of change of one EDF's force (with a lag); 0: unlimited
  spin: [1, -1, -1, 1]            # spin direction of each EDF (+1 / -1), diagonal pairs alike [est]

init:
  stance: terrain                 # terrain: feet stand on the surface, legs and CoM height derived (init.legs and the
                                  #   height in init.position unused); configured: init.* as given, every foot on a
                                  #   surface; free: as given, unchecked
  edge_margin: 0.005              # m, terrain stance on a beam: least distance of a foot from the edge; a foot under
                                  #   its hip nearer than that stands at gait.stance_width instead [est]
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
  seed: 1                         # of every random disturbance (docs/disturbances.md)

fall:
  min_height: 0.25                # m, CoM above the surface below which the walk has fallen
  max_roll: 0.7854                # rad (45 deg)
  max_pitch: 0.7854               # rad (45 deg)
  max_unsupported_time: 0.3       # s, longest time with no foot on a surface (= gait.swing_time) [est]
  max_rise: 0.1                   # m, CoM rise above its initial height [est]

ocp:
  # The optimal thrust problem (docs/model.md §11): J = sum over knots of e'Q e + w'Q_rate w + u'R u,
  # plus speed_weight (average forward speed - gait.velocity)^2; u = EDF wrench (f_z, m_x, m_y, m_z).
  Q_attitude: [30000.0, 60000.0, 60000.0]  # 1/rad^2, roll, pitch, yaw (diagonal, or a 3x3 list) [measured: docs/controllers.md]
  Q_rate: [20.0, 20.0, 2.0]                # s^2/rad^2, body rates [est]
  R_wrench: [0.001, 0.1, 0.1, 0.1]         # 1/N^2 and 1/(N m)^2 (diagonal, or a 4x4 list) [est]
  R_rate: [0.0, 0.0, 0.0, 0.0]             # s^2/N^2 and s^2/(N m)^2, on the wrench's rate of change; 0: none
  speed_weight: 100.0             # s^2/m^2 [est]
  force_margin: 0.3               # N, headroom the plan leaves for the feedback on each EDF [measured: docs/controllers.md]
  force_budget: 3.9               # N, most optimal/mpc ask of one EDF, plan and feedback (at most max_force);
                                  #   the PD walk's peak is 3.96 N: the comparison is at equal peak thrust [measured]
  intervals: 175                  # offline plan: collocation intervals over the walk (20 ms) [est]
  objective: tracking             # tracking (t_f = sim.duration), time_weighted or min_time (t_f free)
  legs: scripted                  # scripted (the gait's joint table) or free (the whole-body plan, docs/whole_body.md)
  edge_margin: 0.002              # m, free legs: stance feet this far inside the beam's edges [est]
  swing_clearance: 0.01           # m, free legs: swing feet this high over the middle half of the swing [est]
  max_height_change: 0.05         # m, free legs: the body's height within this of its start [est: fall.max_rise / 2]
  max_slip_speed: 0.01            # m/s, free legs: largest stance-foot slip [paper: = ground.stribeck_velocity]
  stance_lift: 0.001              # m, free legs: stance feet at most this far above the top face [est]
  max_sink: 0.01                  # m, free legs: feet at most this far below the top face [est: 2 m g / k]
  joint_acceleration_weight: 1.0e-5  # s^4/rad^2, free legs: price on the joint accelerations per knot [est]
  time_weight: 10.0               # 1/s, time_weighted: price on t_f [measured: docs/controllers.md]
  min_time_tracking_weight: 0.01  # 1/s, min_time: weight of the tracking cost beside t_f [est]
  max_roll: 0.08726646259971647   # rad (5 deg), min_time: |roll| bound at every knot
  max_pitch: 0.08726646259971647  # rad (5 deg), min_time: |pitch| bound at every knot
  tf_min_ratio: 0.9               # time_weighted, min_time: shortest walk the plan may pick, x sim.duration
  free_tf_min_ratio: 0.15         # free legs, time_weighted, min_time: shortest walk, x sim.duration [measured: docs/whole_body.md]
  tf_max_ratio: 1.1               # time_weighted, min_time: longest walk, x sim.duration [measured: docs/controllers.md]
  min_time_step: 0.1              # min_time: largest step of t_f's lower bound per solve, x sim.duration [measured]
  smoothing:                      # the optimizer's smooth ground (the simulator keeps its own) [est]
    penetration: 5.0e-4           # m, softplus width of the penetration
    force: 0.5                    # N, softplus width of max(0, normal force)
    edge: 2.0e-3                  # m, sigmoid width of the beam's edge
    friction: 0.05                # m/s, eps of the friction's tanh(v/eps)
  solver: ipopt                   # ipopt | interior_point (hrom's own) [measured: docs/controllers.md]
  hessian: auto                   # exact | gauss_newton | limited_memory | auto (exact for a free t_f,
                                  #   gauss_newton for a fixed one) [measured: see docs/controllers.md]
  max_iterations: 300
  free_max_iterations: 1000       # free legs: per whole-body solve (409 and 396 on the default walk's last two) [measured]
  tolerance: 1.0e-6               # Ipopt's tol, on either solver
  threads: 2                      # for the plan's derivatives (1: the calling thread only) [measured: see docs/controllers.md]
  ipopt: {}                       # more Ipopt options for Ipopt's solves (and solves handed to it), e.g.
                                  #   {print_level: 5, mu_strategy: adaptive}

mpc:
  # The receding horizon solves the ocp problem with its own weights [measured:
  # docs/controllers.md]
  Q_attitude: [30000.0, 50000.0, 50000.0]  # 1/rad^2 [measured: docs/controllers.md, "Tuning"]
  Q_rate: [20.0, 20.0, 2.0]                # s^2/rad^2
  R_wrench: [0.001, 0.1, 0.1, 0.1]         # 1/N^2 and 1/(N m)^2
  R_rate: [0.001, 0.01, 0.01, 0.01]        # s^2/N^2 and s^2/(N m)^2, on the wrench's rate of change [design:
                                           #   docs/controllers.md]
  horizon: 0.25                   # s, with 25 intervals knots 10 ms apart: a 100 Hz mpc.period stays on
                                  #   the knot grid [measured: docs/controllers.md]
  intervals: 25                   # [design: docs/controllers.md]
  period: 0.02                    # s, re-solve period [design: docs/controllers.md]
  plan_start: joined              # joined: each plan starts at the wrench in force (no jump at a re-solve); free
  feedback_scale: 0.25            # PD feedback on the deviation from the plan, times pd.kp and pd.kd; 0: none
                                  #   [design: docs/controllers.md]
  full_range_tilt: 0.005235987755982988  # rad (0.3 deg): above it a solve's EDF bounds drop ocp.force_margin
                                  #   [measured: docs/disturbances.md, "After a push"]
  solver: interior_point          # ipopt | interior_point (hrom's own) [measured: docs/controllers.md]
  hessian: gauss_newton           # exact | gauss_newton | limited_memory [measured: see docs/controllers.md]
  max_iterations: 150             # per solve; a warm one takes 3 (median) [measured: docs/controllers.md]
  tolerance: 0.1                  # Ipopt's tol per solve, on either solver (acceptable 1.0) [measured: see
                                  #   docs/controllers.md]
  max_solve_time: 0.5             # s per solve: wall time on interior_point, Ipopt's max_cpu_time on ipopt; a
                                  #   slower solve falls back to PD
  latency: none                   # none | measured (each solve's wall time) | seconds: when a solve's plan takes
                                  #   over; the solve starts from the state predicted for then
  deadline: 0.0                   # s, wall-clock limit per solve (late: the plan in force goes on); 0: none
  threads: 2                      # for each solve's derivatives (1: the calling thread only) [measured: see docs/controllers.md]
  ipopt: {}                       # more Ipopt options for Ipopt's solves (and solves handed to it), on top of
                                  #   the measured ones (docs/controllers.md)

disturbance:
  # What pushes the robot and what its controllers get wrong; every kind off
  # (docs/disturbances.md).
  push:
    force: [0.0, 0.0, 0.0]        # N, world axes
    torque: [0.0, 0.0, 0.0]       # N m about the CoM, world axes
    point: [0.0, 0.0, 0.0]        # m from the CoM, body axes
    start: 1.0                    # s
    duration: 0.0                 # s; 0: no push
  wind:
    force: [0.0, 0.0, 0.0]        # N, steady, world axes
    gust_intensity: [0.0, 0.0, 0.0]  # N, standard deviation per axis
    gust_time_constant: 0.5       # s
  noise:
    attitude: [0.0, 0.0, 0.0]     # rad, standard deviation (yaw, pitch, roll)
    rate: [0.0, 0.0, 0.0]         # rad/s
    position: [0.0, 0.0, 0.0]     # m
    velocity: [0.0, 0.0, 0.0]     # m/s
    attitude_bias: [0.0, 0.0, 0.0]  # rad
    rate_bias: [0.0, 0.0, 0.0]    # rad/s
    position_bias: [0.0, 0.0, 0.0]  # m
    velocity_bias: [0.0, 0.0, 0.0]  # m/s
    delay: 0.0                    # s
  fault:
    mode: none                    # none | off | stuck | fraction
    fan: FR                       # FR | HR | FL | HL
    start: 1.0                    # s
    force: 0.0                    # N (stuck)
    fraction: 0.5                 # (fraction)
    known: false                  # true: the controllers are told (mode off)
  mismatch:
    mass_scale: 1.0               # the controllers' model over the robot's
    inertia_scale: 1.0
    com_offset: [0.0, 0.0, 0.0]   # m, body axes
    edf_gain_scale: 1.0
    ground_stiffness_scale: 1.0
    friction_scale: 1.0
