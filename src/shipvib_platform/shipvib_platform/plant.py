"""Simulated hexapod: rigid top (seed eq. (19)) driven by six leg-force loops (per-leg PID by default).

``HexapodPlant.advance`` holds a leg-length setpoint and rate (zero-order hold) for a whole
number of control periods. Each control period (default 1 ms):

1. legs from the current state: pose and twist of the top origin, leg lengths l (seed eq. (16)),
   leg rates ``l_dot = J [v; omega]`` and the Jacobian J (``rigid_body_step.top_motion``,
   ``leg_jacobian.leg_kinematics``);
2. leg forces from the controller, F = law(e = l_set - l, e_dot = l_set_dot - l_dot, dt, its
   state) (``controller.Controller``; default ``pid.LegPid``, the seed's per-leg PID, seed sec. 3);
3. leg wrench ``J^T F`` about the top origin (seed eq. (19), ``leg_jacobian.leg_wrench``);
4. one semi-implicit (symplectic) Euler step of Newton-Euler about the centre of mass, with the
   wrench moved to the CoM and gravity (``rigid_body_step.rigid_body_step``).

Integrator choice: semi-implicit (symplectic) Euler. Each period first "kicks" the momenta with
the forces of the sampled state (v += a dt, L += n_c dt), then "drifts" the configuration with
the new momenta (c += v dt; R <- exp([omega dt]x) R with the free-rotation angular velocity
taken at the half step, a second-order rotation update). One force evaluation per period, like
the sampled controller itself; symplectic in translation (undamped leg-spring/mass modes
neither gain nor lose energy; torque-free rotation drifts only at second order), stable for
omega_n dt < 2. The stiffest closed-loop mode of the
eMotion-1500 with the seed gains has |lambda| = 12.3 rad/s (9.9 at full payload), so
|lambda| dt = 0.012 at 1 kHz; the first-order error is pinned by a convergence test against an adaptive
integration of eq. (19), the rotation update by torque-free precession. RK4 would cost four
kinematics + force evaluations per period for accuracy the 1 kHz sampled controller does not
have anyway.

State: centre-of-mass position and velocity, rotation matrix R (top -> base) and angular
momentum about the centre of mass in the base frame, L = I_w omega (one array, layout in
``rigid_body_step``). Newton about the CoM decouples from Euler's equation dL/dt = n_c, which is
the base-frame form of ``I_w omega_dot + omega x I_w omega = n_c`` (body inertia rotated by R,
gyroscopic term); a torque-free body keeps L exactly. Orientation updates are exact rotations
(Rodrigues), R is re-orthonormalised after every ``advance``; there is no Euler-angle singularity
inside; roll, pitch, yaw appear only at the boundary.

Speed: the stages are numba kernels (``@njit(cache=True)``, no fastmath, so IEEE arithmetic in
the written order), compiled on first use and cached in ``__pycache__``; the loop below calls
them once per period. The per-sample outputs (pose, twist, leg lengths and rates) are computed
once per ``advance`` with the numpy kinematics (``_snapshot``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.rotation import euler_from_matrix, quaternion_from_euler, rotation_matrix
from shipvib_common.validation import check_range

from .controller import Controller
from .dynamics import static_leg_forces, top_rigid_body
from .geometry import STANDARD_GRAVITY_M_S2, Hexapod, emotion_1500
from .kinematics import jacobian_from_rotation, leg_vectors_from_rotation, lengths_within_stroke
from .leg_jacobian import leg_errors, leg_kinematics, leg_wrench
from .pid import LegPid, PidGains
from .rigid_body_step import STATE_SIZE, orthonormalise, rigid_body_step, top_motion


def _vector(name: str, value: ArrayLike, n: int, unit: str) -> np.ndarray:
    a = np.array(value, dtype=float)
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be {n} finite values in {unit}, got {value!r}")
    return a


class HexapodPlant:
    """Hexapod top under six leg-force loops (PID by default), integrated at the control rate.

    The legs have no end stops and no actuator dynamics (the controller's force acts directly):
    setpoints outside the stroke are followed; check them with ``kinematics.lengths_within_stroke``.
    State properties are computed on first access after ``advance``/``reset`` and cached.

    Parameters
    ----------
    hexapod : Hexapod
        Layout and masses; default ``emotion_1500()``.
    gains : PidGains
        Per-leg PID gains and force limit of the default controller; default the seed gains.
    control_rate_hz : Hz
        Control and integration rate, (0, 1e6].
    gravity_m_s2 : m/s^2
        Gravity, [0, 100], acting along -z of ``platform_base``.
    controller : Controller, optional
        Leg-force controller instead of ``LegPid(gains)`` (then ``gains`` must not be given).
    """

    def __init__(self, hexapod: Hexapod | None = None, gains: PidGains | None = None,
                 control_rate_hz: float = 1000.0, gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
                 controller: Controller | None = None) -> None:
        self.hexapod = emotion_1500() if hexapod is None else hexapod
        if not isinstance(self.hexapod, Hexapod):
            raise ValueError(f"hexapod must be a Hexapod, got {type(self.hexapod).__name__}")
        if controller is None:
            controller = LegPid(gains)
        elif gains is not None:
            raise ValueError("give gains (for the default PID) or a controller, not both")
        if not isinstance(controller, Controller):
            raise ValueError(f"controller must be a Controller (law, params, state, reset), "
                             f"got {type(controller).__name__}")
        self.controller = controller
        self.control_rate_hz = check_range("control_rate_hz", control_rate_hz, 0.0, 1e6, "Hz", low_open=True)
        self.gravity_m_s2 = check_range("gravity_m_s2", gravity_m_s2, 0.0, 100.0, "m/s^2")
        self.dt_s = 1.0 / self.control_rate_hz
        self.body = top_rigid_body(self.hexapod)
        geo = self.hexapod.geometry
        self._joints = np.hstack([geo.base_joints_m, geo.top_joints_m]).astype(float)  # rows [a_i, b_i]
        self._inv_inertia_matrix = np.linalg.inv(self.body.inertia_kg_m2)
        self._com = np.array(self.body.com_m, dtype=float)
        self._x = np.zeros(STATE_SIZE)      # c, v, R, L (rigid_body_step)
        self._motion = np.zeros(18)         # p, R, v_o, omega of the top origin
        self._lengths = np.zeros(6)
        self._rates = np.zeros(6)
        self._jacobian = np.zeros((6, 6))
        self._error = np.zeros(6)
        self._error_rate = np.zeros(6)
        self._force = np.zeros(6)
        self._wrench = np.zeros(6)
        self._time_s = 0.0
        self._snap: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        self.reset(geo.neutral_position_m, (0.0, 0.0, 0.0), preload=True)

    # --- control ------------------------------------------------------------------------------
    def reset(self, position_m: ArrayLike, rpy_rad: ArrayLike, preload: bool = True,
              twist: ArrayLike | None = None) -> None:
        """Place the top at a pose, zero time, and reset the controller (with or without preload).

        Parameters
        ----------
        position_m : (3,) m
            Top-frame origin in ``platform_base``; the pose must be within the stroke.
        rpy_rad : (3,) rad
            Roll, pitch, yaw of the top.
        preload : bool
            Hand the static leg forces of the pose to ``controller.reset`` (the PID starts its
            integrators there: bumpless start); otherwise it gets None (the PID starts at zero).
        twist : (6,) [m/s, rad/s], optional
            Initial [v_origin; omega] in the base frame; default at rest.
        """
        p = _vector("position_m", position_m, 3, "m")
        a = _vector("rpy_rad", rpy_rad, 3, "rad")
        xd = np.zeros(6) if twist is None else _vector("twist", twist, 6, "m/s and rad/s")
        geo = self.hexapod.geometry
        rot = rotation_matrix(a[0], a[1], a[2])
        legs, _ = leg_vectors_from_rotation(geo, p, rot)
        lengths = np.linalg.norm(legs, axis=-1)
        if not lengths_within_stroke(geo, lengths, tol_m=1e-9):
            raise ValueError(f"reset pose must be within the stroke [{geo.min_leg_length_m:.4f}, "
                             f"{geo.max_leg_length_m:.4f}] m, got leg lengths {np.round(lengths, 4)} m")
        rc = rot @ self.body.com_m
        w = xd[3:]
        x = self._x
        x[0:3] = p + rc
        x[3:6] = xd[:3] + np.cross(w, rc)
        x[6:15] = rot.ravel()
        x[15:18] = rot @ self.body.inertia_kg_m2 @ rot.T @ w
        preload_n = static_leg_forces(self.hexapod, p, a, self.gravity_m_s2) if preload else None
        self._force[:] = self.controller.reset(preload_n)
        self._time_s = 0.0
        self._snap = None

    def advance(self, setpoint_lengths_m: ArrayLike, setpoint_rates_m_s: ArrayLike, duration_s: float) -> None:
        """Run the closed loop for ``duration_s`` with the setpoint and its rate held (ZOH).

        Parameters
        ----------
        setpoint_lengths_m : (6,) m
            Leg-length setpoints l_set, legs 1..6.
        setpoint_rates_m_s : (6,) m/s
            Setpoint rates l_set_dot (feed-forward for the D term; zeros if unknown).
        duration_s : s
            A whole number (>= 1) of control periods.
        """
        ls = _vector("setpoint_lengths_m", setpoint_lengths_m, 6, "m")
        lsd = _vector("setpoint_rates_m_s", setpoint_rates_m_s, 6, "m/s")
        steps = float(duration_s) * self.control_rate_hz
        n = round(steps) if math.isfinite(steps) else 0
        if n < 1 or abs(steps - n) > 1e-6 * n:
            raise ValueError(f"duration_s must be a positive whole multiple of the control period "
                             f"{self.dt_s:g} s, got {duration_s!r}")
        self._run(ls, lsd, n)

    def _run(self, ls: np.ndarray, lsd: np.ndarray, n: int) -> None:
        """``n`` control periods, the stages of the module docstring (each a compiled kernel)."""
        x, motion, lengths, rates, jac = self._x, self._motion, self._lengths, self._rates, self._jacobian
        error, error_rate, force, wrench = self._error, self._error_rate, self._force, self._wrench
        law, params, state = self.controller.law, self.controller.params, self.controller.state
        joints, com, inv_inertia = self._joints, self._com, self._inv_inertia_matrix
        mass, gravity, dt = self.body.mass_kg, self.gravity_m_s2, self.dt_s
        for _ in range(n):
            top_motion(x, com, inv_inertia, motion)                          # p, R, v_o, omega
            leg_kinematics(motion, joints, lengths, rates, jac)              # seed eq. (16); l_dot = J [v_o; omega]
            leg_errors(ls, lsd, lengths, rates, error, error_rate)           # e = l_set - l, e_dot
            law(error, error_rate, dt, params, state, force)                 # the controller (PID: seed sec. 3)
            leg_wrench(force, jac, wrench)                                   # J^T F, seed eq. (19)
            rigid_body_step(x, wrench, com, inv_inertia, mass, gravity, dt)  # semi-implicit Euler
        orthonormalise(x)
        self._time_s += n * dt
        self._snap = None

    # --- state --------------------------------------------------------------------------------
    def _snapshot(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Origin position, twist, leg lengths and leg rates of the current state (cached).

        Once per sample, not per control period: the numpy kinematics, not the compiled stages.
        """
        if self._snap is not None:
            return self._snap
        rot = self.rotation
        omega = rot @ (self._inv_inertia_matrix @ (rot.T @ self._x[15:18].copy()))  # omega = R I^-1 R^T L
        r_com = rot @ self.body.com_m
        position = self._x[0:3].copy() - r_com
        twist = np.concatenate([self._x[3:6].copy() - np.cross(omega, r_com), omega])
        geo = self.hexapod.geometry
        legs, _ = leg_vectors_from_rotation(geo, position, rot)  # seed eq. (16)
        rates = jacobian_from_rotation(geo, position, rot) @ twist  # l_dot = J [v; omega]
        self._snap = (position, twist, np.linalg.norm(legs, axis=-1), rates)
        return self._snap

    @property
    def time_s(self) -> float:
        """Simulated time [s] since the last ``reset``."""
        return self._time_s

    @property
    def rotation(self) -> np.ndarray:
        """Top -> base rotation matrix, shape (3, 3)."""
        return self._x[6:15].reshape(3, 3).copy()

    @property
    def position_m(self) -> np.ndarray:
        """Top-frame origin [m] in ``platform_base``, shape (3,)."""
        return np.array(self._snapshot()[0])

    @property
    def rpy_rad(self) -> np.ndarray:
        """Roll, pitch, yaw [rad] of the top (ZYX), shape (3,)."""
        return euler_from_matrix(self.rotation)

    @property
    def quaternion_xyzw(self) -> np.ndarray:
        """Orientation of the top as a unit quaternion [x, y, z, w]."""
        return quaternion_from_euler(*self.rpy_rad)

    @property
    def angular_momentum_n_m_s(self) -> np.ndarray:
        """Angular momentum [N m s] about the centre of mass, base frame, shape (3,)."""
        return self._x[15:18].copy()

    @property
    def velocity(self) -> np.ndarray:
        """Twist [v_origin (m/s); omega (rad/s)] of the top in ``platform_base``, shape (6,)."""
        return np.array(self._snapshot()[1])

    @property
    def leg_lengths_m(self) -> np.ndarray:
        """Leg lengths [m] at the current pose, legs 1..6, shape (6,)."""
        return np.array(self._snapshot()[2])

    @property
    def leg_velocities_m_s(self) -> np.ndarray:
        """Leg rates [m/s] at the current state, ``J [v; omega]``, shape (6,)."""
        return np.array(self._snapshot()[3])

    @property
    def leg_forces_n(self) -> np.ndarray:
        """Leg forces [N] applied during the latest control period (after ``reset``: the controller's first output)."""
        return self._force.copy()

    @property
    def integral_n(self) -> np.ndarray:
        """Controller state: for the PID its integrators [N], shape (6,)."""
        return np.array(self.controller.state)

    @property
    def leg_state(self) -> np.ndarray:
        """Rows length [m], velocity [m/s], force [N] by legs 1..6 (contract.LEG_STATE_FIELDS), (3, 6)."""
        _, _, lengths, rates = self._snapshot()
        return np.array([lengths, rates, self._force])
