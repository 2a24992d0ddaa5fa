# configs/env/cs25.yaml with domain randomisation (gustenv.envs.DomainRandomization) and air data:
# the training distribution of a policy meant for the robustness protocol. Per episode the env
# draws the Mach number on a 0.01 grid over 0.3 to 0.8 (the airspeed and the dynamic pressure
# follow; the altitude, the chord and the control step in chords are kept), a sensor-noise factor
# of 0 to 2 times the standard noise (gustenv.envs.observation.SENSOR_NOISE), a compute delay of
# 0 to 2 control steps and a rate-limit factor of 0.6 to 1 (actuator degradation). The policy
# reads the Mach number and the dynamic pressure (air_data). The protocol's test cases are fixed
# gusts that the "train" distribution draws from continuous ranges, never as such.
mach: [0.3, 0.5, 0.7]                # one block of envs each, and the evaluation's Mach numbers;
                                     # every episode draws its own from the range below
chord: 2.0
altitude: 5000.0
fidelity: rom
actuator: flap
episode_steps: 400
preview_distances: [0.5, 1.0, 2.0]   # [chords upstream of the leading edge]
air_data: true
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
randomization:
  mach: [0.3, 0.8]
  mach_resolution: 0.01
  sensor_noise: [0.0, 2.0]
  delay_steps: [0, 2]
  rate_factor: [0.6, 1.0]
