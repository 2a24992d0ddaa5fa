# Environment of the reference agents: GustEnvConfig overrides (fields of gustenv.envs.GustEnvConfig;
# the nested `gusts:` mapping holds GustDistribution fields). Units as in the dataclasses: SI,
# degrees only in *_deg fields, distances in chords where the field says so.
#
# Three flight conditions, M = 0.3, 0.5 and 0.7 at 5000 m ISA (U about 96, 160 and 224 m/s)
# with a 2 m chord: the Mach numbers, altitude and chord of the "cs25-1cos" suite. A list of
# Mach numbers is read by agents/train.py (one block of sub-environments per Mach number, each
# on its own reduced-order model); the observation does not include the Mach number.
# A trailing-edge flap (hinge at 0.75 c) is the only actuator.
# 400 control steps of 0.1 chord = 40 chords (80 m, 0.5 s) per training episode: 1-cos gusts up
# to H of about 37 m pass completely, longer ones partly (the default episode is ~1200 steps).
mach: [0.3, 0.5, 0.7]
chord: 2.0
altitude: 5000.0
fidelity: rom
actuator: flap
episode_steps: 400
preview_distances: [0.5, 1.0, 2.0]   # [chords upstream of the leading edge]
# Training reward: lift-focused weights. The env's defaults (reward_cm 0.1, reward_effort 0.01)
# price the flap's pitching moment and travel about as high as the lift itself, so that their
# optimum leaves a lift residual on long gusts; these weights aim at the benchmark's headline,
# the lift. The benchmark scores every controller with the default weights (its cost J).
reward_cl: 1.0
reward_cm: 0.01
reward_effort: 0.001
reward_rate: 0.001
gusts:
  families: [1cos, sharp, vonkarman]
  random_sign: true
  gradient: [9.0, 107.0]             # CS-25 gust gradient H [m]
  cs25_fraction: [0.5, 1.0]          # of U_ds(H, altitude) [-]
  flight_profile_alleviation: 1.0    # F_g [-]
  sharp_amplitude: [2.0, 15.0]       # [m/s]
  turbulence_fraction: [0.1, 0.3]    # sigma_w / U_sigma [-]
