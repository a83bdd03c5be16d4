# Parameters of the rig nodes (a ROS 2 parameter file). `turbo-rig rig config/rig.yaml` passes
# it to every node (--ros-args --params-file); the same file works with
# `ros2 run turbo_rig simulator --ros-args --params-file config/rig.yaml`.
# Relative file names are looked up in the working directory, then in config/.
/**:
  ros__parameters:
    config: paper_turbocharger.yaml       # rotor-bearing model (SI units)

turbo_rig_sweep:
  ros__parameters:
    profile: profile_runup.yaml           # run-up omega_bar 1 -> 10 at 1 bar
    lookahead: 0.04                       # s, two simulator chunks: it never waits
    rate: 1000.0                          # Hz (sim time), setpoints once per /clock tick
    wait_nodes: turbo_rig_simulator,turbo_rig_recorder   # start once they subscribe

turbo_rig_simulator:
  ros__parameters:
    real_time_factor: 0.0                 # 0 = as fast as possible, 1.0 = wall clock
    chunk: 0.02                           # s of sim time per integration chunk
    waveform_rate: 20000.0                # Hz, waveform block sample rate
    inspection_rate: 100.0                # Hz, decimated positions / speeds / eccentricities
    orbit_every: 1                        # one orbit polygon per revolution
    settle: 0.05                          # s at the initial speed before t = 0
    setpoint_sync: true
    wait_first_setpoint: 30.0             # s (wall) to wait for the sweep
    # t = 0 only once these subscribe to the simulator's topics: nothing of the run is lost,
    # however the nodes are started (turbo-rig rig, ros2 run, ros2 launch)
    wait_nodes: turbo_rig_analyzer,turbo_rig_recorder,turbo_rig_sweep
    method: bdf                           # config | rodas5p | rodas4 | bdf (fastest here)
    rtol: 5.0e-7                          # BDF: strobe error 5e-6 of C_i + C_o, within 1e-5
                                          # (tests/test_rig_tolerance.py)
    atol: 1.0e-8                          # scaled states, as in the bench's accuracy check

turbo_rig_analyzer:
  ros__parameters:
    window_revs: 32                       # revolutions per analysis window
    step_revs: 8                          # revolutions between windows
    max_order: 2.0
    onset_on: 0.02                        # subsynchronous amplitude / film clearance
    onset_off: 0.01                       # hysteresis
    onset_min_windows: 3                  # consecutive unstable windows for an onset
    onset_max_gap: 1
    onset_skip_windows: 3                 # start-up transient: first windows ignored
    onset_merge_within: 80.0              # rad/s: closer intervals of a film are one
    contact_eccentricity: 0.98
    wait_nodes: turbo_rig_recorder        # first results only once it records every topic
    stop_on_done: true                    # exit once the last block is analysed

turbo_rig_recorder:
  ros__parameters:
    include: /rig,/clock,/diagnostics
    stop_on_done: true                    # finalise once the analyzer's last window is in
