# A short run-up for a first look: omega_bar 1 -> 10 in 1 s of simulated time (the main
# job, config/rig.yaml, takes 3.3 s), lighter waveform rate. `turbo-rig rig config/rig_quick.yaml`
/**:
  ros__parameters:
    config: paper_turbocharger.yaml

turbo_rig_sweep:
  ros__parameters:
    profile: profile_runup_quick.yaml
    lookahead: 0.04                       # s, two simulator chunks
    rate: 1000.0
    wait_nodes: turbo_rig_simulator,turbo_rig_recorder

turbo_rig_simulator:
  ros__parameters:
    real_time_factor: 0.0
    chunk: 0.02
    waveform_rate: 10000.0
    inspection_rate: 50.0
    orbit_every: 1
    settle: 0.05
    wait_first_setpoint: 30.0
    wait_nodes: turbo_rig_analyzer,turbo_rig_recorder,turbo_rig_sweep
    method: bdf
    rtol: 1.0e-7
    atol: 1.0e-9

turbo_rig_analyzer:
  ros__parameters:
    window_revs: 32
    step_revs: 8
    max_order: 2.0
    stop_on_done: true

turbo_rig_recorder:
  ros__parameters:
    include: /rig,/clock,/diagnostics
    stop_on_done: true                    # finalise once the analyzer's last window is in
