# Training environment of the elastic reference agents (gustenv/AeroelasticGustAlleviation-v0;
# GustEnvConfig overrides of its preset, gustenv.envs.presets.aeroelastic_config): the Mach
# numbers of the aeroelastic-cs25 suite (one block of sub-environments each), the gust families
# of the certification cases (CS-25 1-cos over the whole gradient range, sharp-edged gusts and
# von Karman turbulence) instead of the preset's broader mix, and episodes of 800 control steps
# (80 chords): the section's response to a long gust outlasts the 400 steps of the clamped
# agents. The reward is the preset's: the bending and torsion loads, the flap travel and rate.
mach: [0.3, 0.4, 0.5]
episode_steps: 800
gusts:
  families: [1cos, sharp, vonkarman]
  random_sign: true
  gradient: [9.0, 107.0]             # CS-25 gust gradient H [m]
  cs25_fraction: [0.5, 1.0]          # of U_ds(H, altitude) [-]
  flight_profile_alleviation: 1.0    # F_g [-]
  sharp_amplitude: [2.0, 15.0]       # [m/s]
  turbulence_fraction: [0.1, 0.3]    # sigma_w / U_sigma [-]
