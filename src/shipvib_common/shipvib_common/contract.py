"""The topic contract (docs/topics.md), in one place: names, layout field names, frames.

Labelled Float64MultiArray layouts (see ``shipvib_common.multiarray``) are row-major
2-D arrays: ``dim[0]`` counts the fields and its label lists their names,
``dim[1]`` counts the items (points, legs).
"""

CLOCK = "/clock"
WAVE_ELEVATION = "/waves/elevation"
SHIP_POSE = "/ship/pose"
PLATFORM_REFERENCE = "/platform/reference"
LEG_SETPOINTS = "/platform/leg_setpoints"
PLATFORM_POSE = "/platform/pose"
LEG_STATE = "/platform/leg_state"
RUN_COMPLETE = "/shipvib/run_complete"  # latched std_msgs/UInt64: samples published, once the run is over

WORLD_FRAME = "world"
PLATFORM_BASE_FRAME = "platform_base"

#: Rows of /waves/elevation: elevation [m], its time derivative [m/s], and the
#: surface slopes d(eta)/dx, d(eta)/dy [-] in the world (ENU) frame, at each hull point.
WAVE_FIELDS = ("eta_m", "eta_dot_m_s", "slope_x", "slope_y")

#: Rows of /platform/leg_state, each with one column per leg 1..6.
#: Rows of /platform/leg_state (columns: legs 1..6): the leg's motion, its drive's delivered force
#: and the controller's command, the end-stop force, then counts since the start of the run:
#: control periods beyond the force, velocity and acceleration limits, and end-stop contacts.
LEG_STATE_FIELDS = ("length_m", "velocity_m_s", "acceleration_m_s2", "force_n", "command_n", "end_stop_force_n",
                    "force_limited_periods", "velocity_limited_periods", "acceleration_limited_periods",
                    "end_stop_contacts")

N_LEGS = 6

# Topics beyond the seven of the original contract (it allows more: "more topics are welcome").
HULL_POINTS = "/ship/hull_points"  # latched: hull sample points (fields x_m, y_m; world ENU, mean position)
RECORDER_READY = "/shipvib/recorder_ready"  # latched std_msgs/Bool: the recorder has matched every topic
RECORDED = "/shipvib/recorded"  # std_msgs/UInt64: samples the recorder holds on every per-sample topic
RUN_PARAMETERS = "/shipvib/run_parameters"  # std_msgs/String, in the bag only: every node's parameters (YAML)
PLATFORM_CONDITIONING = "/platform/conditioning"  # Float64MultiArray: what the conditioner did to each axis

#: Columns of /platform/conditioning: the six axes of a pose, in the order of a pose [m, m, m, rad, rad, rad].
AXES = ("x", "y", "z", "roll", "pitch", "yaw")
#: Rows of /platform/conditioning (one message per /platform/reference, its stamp):
#: ``unlimited`` the conditioned but unlimited motion, offset from the neutral pose [m, rad] (washout and the
#: scale: paper the fixed scales, auto the adaptive gain); ``gain`` the scale applied [-]; ``limited`` 1 where
#: a soft limit (per axis, or the workspace's on every axis) changed the axis; ``envelope`` how much of the step
#: towards the limited pose the envelope held back, 0 (free) .. 1 (braking); ``engagement`` the engage/park
#: weight, 0 (neutral) .. 1 (engaged). The last two are one value, repeated in each column.
CONDITIONING_FIELDS = ("unlimited", "gain", "limited", "envelope", "engagement")

# The motion of a point P on board, fixed at ``point_m`` (body FLU, from the CG) of ship_motion: one message
# per /ship/pose, same stamp, all in the world frame (lever-arm transform, ``shipvib_common.lever_arm``).
SHIP_POINT_POSE = "/ship/point/pose"  # PoseStamped: P's position p + R r [m]; orientation the ship's
SHIP_POINT_TWIST = "/ship/point/twist"  # TwistStamped: linear v + omega x R r [m/s]; angular omega [rad/s]
SHIP_POINT_ACCEL = "/ship/point/accel"  # AccelStamped: linear a + alpha x rho + omega x (omega x rho)
#                                         [m/s^2], rho = R r; angular alpha [rad/s^2]
SHIP_POINT_TOPICS = (SHIP_POINT_POSE, SHIP_POINT_TWIST, SHIP_POINT_ACCEL)

HULL_POINT_FIELDS = ("x_m", "y_m")

#: Latched Float64MultiArray, published once by wave_generator: the sea's harmonic components, one item per
#: component (item label ``component``), so a ship model can synthesise its own wave loads. Rows: angular
#: frequency [rad/s], wave number [rad/m], direction of travel (world ENU, CCW from +x = the ship's mean
#: heading) [rad], amplitude [m], phase [rad] and the start-up ramp [s] (the same in every column):
#: eta(x, y, t) = r(t) sum_i a_i cos(omega_i t - k_i (x cos mu_i + y sin mu_i) + eps_i), r the ramp factor.
WAVE_COMPONENTS = "/waves/components"
WAVE_COMPONENT_FIELDS = ("omega_rad_s", "k_rad_m", "direction_rad", "amplitude_m", "phase_rad", "ramp_s")

# What a ROS user looks at: typed and named leg data, the tracking error, a 3D scene and TF.
JOINT_STATES = "/platform/joint_states"  # sensor_msgs/JointState: the legs, stamped like /platform/pose
#: Joint names of /platform/joint_states: position = leg length [m], velocity [m/s], effort = the force the
#: leg's drive delivers [N] (the rows length_m, velocity_m_s and force_n of /platform/leg_state).
JOINT_NAMES = tuple(f"leg_{i}" for i in range(1, N_LEGS + 1))
TRACKING_ERROR = "/platform/tracking_error"  # Float64MultiArray: actual minus reference, one per /platform/pose
#: Rows of /platform/tracking_error (columns x, y, z: label ``component``), all in ``platform_base``:
#: ``position_m`` the position error p_actual - p_reference [m]; ``rotation_rad`` the rotation vector
#: (axis times angle) of R_actual R_reference^T [rad], whose norm is the report's orientation error;
#: ``euler_rad`` the roll, pitch and yaw of the actual pose minus the reference's, wrapped to (-pi, pi] [rad].
TRACKING_ERROR_FIELDS = ("position_m", "rotation_rad", "euler_rad")
HULL_BOX = "/ship/hull_box"  # latched Float64MultiArray: the hull's box (fields HULL_BOX_FIELDS, one item)
#: Rows of /ship/hull_box: length, beam and depth (keel to deck) of the box hull, and the CG above the keel [m].
HULL_BOX_FIELDS = ("length_m", "beam_m", "height_m", "kg_m")
SCENE_MARKERS = "/scene/markers"  # visualization_msgs/MarkerArray: the 3D scene, at a reduced rate
TF = "/tf"  # tf2_msgs/TFMessage: in the bag only (the recorder writes it from the poses it records)
TF_STATIC = "/tf_static"  # tf2_msgs/TFMessage: in the bag only, at t = 0: world -> lab -> platform_base

SHIP_FRAME = "ship"  # the ship's CG, body axes (FLU): world -> ship is /ship/pose
SHIP_POINT_FRAME = "ship_point"  # the point on board: world -> ship_point is /ship/point/pose
LAB_FRAME = "lab"  # the laboratory floor where the platform stands, fixed in world
PLATFORM_TOP_FRAME = "platform_top"  # the top frame as it is: platform_base -> platform_top is /platform/pose
PLATFORM_REFERENCE_FRAME = "platform_reference"  # the top frame as asked: /platform/reference
#: world -> lab, fixed: the laboratory floor on the still-water plane, 25 m to starboard of the ship's mean CG,
#: axes parallel to world's, so that the ship and the platform show side by side in one 3D view [m].
LAB_IN_WORLD_M = (0.0, -25.0, 0.0)
#: lab -> platform_base, fixed: the platform's base frame at the lab's origin, axes parallel [m].
PLATFORM_BASE_IN_LAB_M = (0.0, 0.0, 0.0)

#: Message type of every recorded topic.
TOPIC_TYPES = {
    CLOCK: "rosgraph_msgs/msg/Clock",
    WAVE_ELEVATION: "std_msgs/msg/Float64MultiArray",
    SHIP_POSE: "geometry_msgs/msg/PoseStamped",
    PLATFORM_REFERENCE: "geometry_msgs/msg/PoseStamped",
    LEG_SETPOINTS: "std_msgs/msg/Float64MultiArray",
    PLATFORM_POSE: "geometry_msgs/msg/PoseStamped",
    LEG_STATE: "std_msgs/msg/Float64MultiArray",
    HULL_POINTS: "std_msgs/msg/Float64MultiArray",
    WAVE_COMPONENTS: "std_msgs/msg/Float64MultiArray",
    RUN_COMPLETE: "std_msgs/msg/UInt64",
    RUN_PARAMETERS: "std_msgs/msg/String",
    SHIP_POINT_POSE: "geometry_msgs/msg/PoseStamped",
    SHIP_POINT_TWIST: "geometry_msgs/msg/TwistStamped",
    SHIP_POINT_ACCEL: "geometry_msgs/msg/AccelStamped",
    PLATFORM_CONDITIONING: "std_msgs/msg/Float64MultiArray",
    JOINT_STATES: "sensor_msgs/msg/JointState",
    TRACKING_ERROR: "std_msgs/msg/Float64MultiArray",
    HULL_BOX: "std_msgs/msg/Float64MultiArray",
    SCENE_MARKERS: "visualization_msgs/msg/MarkerArray",
    TF: "tf2_msgs/msg/TFMessage",
    TF_STATIC: "tf2_msgs/msg/TFMessage",
}

#: Topics the recorder writes itself, from what it records (nothing publishes them on the graph).
SYNTHESISED_TOPICS = (RUN_PARAMETERS, TF, TF_STATIC)
#: Recorded topics with one message that late subscribers still get (LATCHED_QOS; in the bag at t = 0 but the
#: run's end).
LATCHED_TOPICS = frozenset({HULL_POINTS, WAVE_COMPONENTS, HULL_BOX, RUN_COMPLETE, RUN_PARAMETERS, TF_STATIC})

#: The seven contract topics, the three of the point on board, the conditioner's account, the joint states and
#: the tracking error carry one message per sample of a run.
PER_SAMPLE_TOPICS = (
    CLOCK, WAVE_ELEVATION, SHIP_POSE, PLATFORM_REFERENCE, LEG_SETPOINTS, PLATFORM_POSE, LEG_STATE,
    *SHIP_POINT_TOPICS, PLATFORM_CONDITIONING, JOINT_STATES, TRACKING_ERROR,
)

#: A Float64MultiArray has no header: its k-th message takes the stamp of the k-th message
#: of the stamped topic published with it by the same node for the same sample.
STAMP_SIBLING = {WAVE_ELEVATION: CLOCK, LEG_SETPOINTS: PLATFORM_REFERENCE, LEG_STATE: PLATFORM_POSE,
                 PLATFORM_CONDITIONING: PLATFORM_REFERENCE, TRACKING_ERROR: PLATFORM_POSE}
