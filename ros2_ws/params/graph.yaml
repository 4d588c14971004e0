# shipvib graph parameters (ROS 2 parameter file). Every value is in SI units (angles in rad).
# "/**" applies to every node; a node's own section wins over it; later files on the
# command line (case*.yaml, run-time overrides) win over this one.
/**:
  ros__parameters:
    # Run-wide: every node that declares one of these must run with the same value.
    sample_rate_hz: 100.0        # samples per simulated second (wave_generator, signal_conditioner, hexapod_plant)
    duration_s: 300.0            # simulated duration [s]: the wave generator ends the run, the conditioner parks
    max_velocity_m_s: 0.6        # leg limits: the plant's drives enforce them, the conditioner's envelope keeps
    max_acceleration_m_s2: 10.0  # within them
    leg_margin_m: 0.05           # the envelope: every leg set-point this far inside the stroke ...
    braking_m_s2: 2.0            # ... braked at this deceleration when the motion would leave it
    mode: lockstep               # lockstep (sim time, lossless, as fast as it goes) | realtime (wall-paced)

wave_generator:
  ros__parameters:
    realtime_factor: 1.0         # realtime mode: sim seconds per wall second
    wait_for_recorder: true      # start once the recorder has matched every topic

ship_motion:
  ros__parameters:
    use_sim_time: true
    length_m: 137.0              # seed sec. 3.2
    beam_m: 15.0
    height_m: 16.0
    mass_kg: 2.5e6               # an erratum of the seed (docs/models.md): "D = 25e5 N" read as 2.5e6 kg
    kg_m: 2.5                    # seed "Zg": CG height above the keel
    nx: 28                       # waterplane sample grid along the length
    ny: 5                        # ... and across the beam

signal_conditioner:
  ros__parameters:
    use_sim_time: true
    xy_scale: 0.05               # surge/sway reduced to small oscillations (seed sec. 3.3)
    z_scale: 0.04                # heave scaled to the platform's heave capability
    angle_scale: 1.0             # angles passed 1:1 ...
    angle_limit_rad: 0.26        # ... and limited (soft) to 15 deg
    conditioning: paper          # paper (the seed's processing) | auto (the most faithful that fits)
    engage_s: 5.0                # blend in from the neutral pose ...
    park_s: 5.0                  # ... and back to it at the end

hexapod_plant:
  ros__parameters:
    use_sim_time: true
    kp_n_per_m: 5.0e4            # seed sec. 3.3 PID gains per leg
    ki_n_per_m_s: 2.0e4
    kd_n_s_per_m: 4.0e3
    control_rate_hz: 1000.0      # internal control and integration rate
    payload_kg: 0.0

recorder:
  ros__parameters:
    idle_timeout_s: 10.0
