# A simulated PROXY of the real Pioneer I (paper Table I, "Pioneer I (Real)"): the simulated
# Pioneer (pioneer.yaml) with the disturbances that separate the real robot from the paper's
# simulator. No figure of this robot is a real-robot result; every one is labelled a proxy.
# Each disturbance below is a BaseNoise setting (hri_pipeline/sim/noise.py); its value is our
# reasoning about a 1990s Pioneer I with on-board vision, not a measurement.
defaults:
  - pioneer
  - _self_

name: pioneer_real
label: simulated proxy of the real Pioneer (not a real-robot result)
world:
  noise:
    enabled: true
    latency_ticks: 1                  # actuation delay 50 ms (as the simulator's): a command crosses
                                      # the serial link to the P2OS controller
    sensing_latency_ticks: 1          # the pose the controller sees is 50 ms old: a 25 Hz camera frame
                                      # and its processing. Together a 100 ms loop delay; 100 ms more
                                      # (2 + 2 ticks) makes goto_pose's controller oscillate (16 random
                                      # drives: 16.7 s instead of 6.7 s), and the real robot's worked
    localisation_drift_std_m: 0.03    # vision self-localisation on the field line model is off by a
    localisation_drift_corr: 0.98     # few cm, slowly varying (correlation time ~2.5 s at 20 Hz)
    position_std_m: 0.02              # frame-to-frame jitter of that estimate (sim: 1 cm)
    heading_std_rad: 0.02
    slip_mean: 0.05                   # wheel slip on carpet, larger and more variable than the
    slip_std: 0.03                    # simulator's 2 % +- 1.5 %
    v_rel_std: 0.05                   # actuation noise of worn motors and a sagging battery
    omega_rel_std: 0.08               # (sim: 3 % and 5 %)
actions:
  goto_pose:
    n_train: 290                      # as many episodes as the paper's real goToPose row
  dribble_ball:
    n_train: 202                      # ... and dribbleBall row
  goto_pose_near_ball:
    failure_model: false              # the subgoal machinery's models are not part of Table I
  approach_ball_from_subgoal:
    failure_model: false
  approach_ball_guard:
    failure_model: false
