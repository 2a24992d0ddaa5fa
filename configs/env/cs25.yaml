# Environment of the reference agents: GustEnvConfig overrides (fields of gustenv.envs.GustEnvConfig;
# the nested `gusts:` mapping holds GustDistribution fields). Units as in the dataclasses: SI,
# degrees only in *_deg fields, distances in chords where the field says so.
#
# One flight condition, M = 0.5 at 5000 m ISA (U about 160 m/s) with a 2 m chord: the
# benchmark's altitude and chord, and the middle Mach number of the "cs25-1cos" suite (which also
# flies M = 0.3 and 0.7: a policy trained here is extrapolated there).
# A trailing-edge flap (hinge at 0.75 c) is the only actuator.
# 400 control steps of 0.1 chord = 40 chords (80 m, 0.5 s) per training episode: 1-cos gusts up
# to H of about 37 m pass completely, longer ones partly (the default episode is ~1200 steps).
mach: 0.5
chord: 2.0
altitude: 5000.0
fidelity: rom
actuator: flap
episode_steps: 400
preview_distances: [0.5, 1.0, 2.0]   # [chords upstream of the leading edge]
gusts:
  families: [1cos, sharp, vonkarman]
  random_sign: true
  gradient: [9.0, 107.0]             # CS-25 gust gradient H [m]
  cs25_fraction: [0.5, 1.0]          # of U_ds(H, altitude) [-]
  flight_profile_alleviation: 1.0    # F_g [-]
  sharp_amplitude: [2.0, 15.0]       # [m/s]
  turbulence_fraction: [0.1, 0.3]    # sigma_w / U_sigma [-]
