"""Physical constants shared by every core."""

#: Nanoseconds per second: sample times and stamps are integer nanoseconds.
NS_PER_S = 1_000_000_000

#: Standard gravity [m/s^2] (3rd CGPM 1901; ISO 80000-3). One value for waves, ship and platform.
STANDARD_GRAVITY_M_S2 = 9.80665
