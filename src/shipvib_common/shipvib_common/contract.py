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
    RUN_COMPLETE: "std_msgs/msg/UInt64",
    RUN_PARAMETERS: "std_msgs/msg/String",
    SHIP_POINT_POSE: "geometry_msgs/msg/PoseStamped",
    SHIP_POINT_TWIST: "geometry_msgs/msg/TwistStamped",
    SHIP_POINT_ACCEL: "geometry_msgs/msg/AccelStamped",
    PLATFORM_CONDITIONING: "std_msgs/msg/Float64MultiArray",
}

#: The seven contract topics, the three of the point on board and the conditioner's account carry one message
#: per sample of a run.
PER_SAMPLE_TOPICS = (
    CLOCK, WAVE_ELEVATION, SHIP_POSE, PLATFORM_REFERENCE, LEG_SETPOINTS, PLATFORM_POSE, LEG_STATE,
    *SHIP_POINT_TOPICS, PLATFORM_CONDITIONING,
)

#: A Float64MultiArray has no header: its k-th message takes the stamp of the k-th message
#: of the stamped topic published with it by the same node for the same sample.
STAMP_SIBLING = {WAVE_ELEVATION: CLOCK, LEG_SETPOINTS: PLATFORM_REFERENCE, LEG_STATE: PLATFORM_POSE,
                 PLATFORM_CONDITIONING: PLATFORM_REFERENCE}
