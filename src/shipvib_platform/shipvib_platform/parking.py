"""Park on lost set-points: the plant's own way back to the neutral pose when its set-points stop.

A motion system whose host stops sending set-points must not freeze mid-motion, nor jump: it parks.
:class:`Parking` continues the plant sample by sample from the last reference it received, along
the engage/park generator's :class:`~shipvib_platform.engagement.ParkTrajectory` (the last
reference's rate kept at the start, the neutral pose at rest after ``park_s``), through the
conditioner's :class:`~shipvib_platform.envelope.Envelope` (same margins, same leg limits), whose
poses' inverse kinematics are the set-points the plant follows. The ``hexapod_plant`` node starts
it in realtime mode when no set-point came for ``setpoint_timeout_s``.
"""

from __future__ import annotations

import numpy as np

from .engagement import ParkTrajectory
from .envelope import Envelope
from .sampling import SampledPlant

#: How long past its time a park may go on to reach the neutral pose at rest [s].
OVERTIME_S = 10.0


class Parking:
    """Drives a :class:`SampledPlant` from its last reference to the neutral pose, one sample per :meth:`step`.

    Parameters
    ----------
    plant : SampledPlant
        The plant, after at least two samples.
    envelope : Envelope
        The envelope the park keeps (its state is set from the plant's last two references).
    park_s : s
        Length of the park.
    period_ns : ns
        Sample period of the park's samples.
    """

    def __init__(self, plant: SampledPlant, envelope: Envelope, park_s: float, period_ns: int) -> None:
        last, previous = plant.last_references
        self.plant, self.envelope, self.period_ns, self.park_s = plant, envelope, period_ns, park_s
        self.neutral = plant.plant.hexapod.geometry.neutral_pose
        self.trajectory = ParkTrajectory(last, (last - previous) / (period_ns * 1e-9), self.neutral, park_s)
        envelope.resume(last, previous)
        self.start_ns = self.t_ns = plant.t_ns

    @property
    def done(self) -> bool:
        """The park is over: its time has passed and the set-point is the neutral pose at rest.

        (Or ``OVERTIME_S`` more have passed: a safeguard, never reached when the park starts inside
        the envelope, as the envelope's approach converges.)
        """
        elapsed = (self.t_ns - self.start_ns) * 1e-9
        at_rest = np.array_equal(self.envelope.pose, self.neutral) and not self.envelope.leg_rates_m_s.any()
        return elapsed >= self.park_s and (at_rest or elapsed >= self.park_s + OVERTIME_S)

    def step(self) -> int:
        """Advance the plant one sample along the park; that sample's time [ns]."""
        self.t_ns += self.period_ns
        pose, legs, _ = self.envelope.step(self.trajectory.pose((self.t_ns - self.start_ns) * 1e-9))
        self.plant.sample(self.t_ns, legs, pose[:3], pose[3:])
        return self.t_ns
