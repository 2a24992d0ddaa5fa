algo: sac
env_id: gustenv/GustAlleviation-v0
seed: 1
timesteps: 100000
num_timesteps: 100002
n_envs: 6
device: cpu
policy: MlpPolicy
normalize:
  norm_obs: true
  norm_reward: false
policy_kwargs: dict(net_arch=[256, 256])
hyperparameters:
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  tau: 0.02
  gamma: 0.98
  train_freq: 1
  gradient_steps: 3
  ent_coef: auto
env_config:
  mach:
  - 0.3
  - 0.5
  - 0.7
  chord: 2.0
  altitude: 5000.0
  speed_of_sound: null
  airspeed: null
  fidelity: rom
  n_panels: 40
  dt: 0.025
  control_period: 4
  episode_duration: null
  episode_steps: 400
  actuator: flap
  hinge: 0.75
  pitch_pivot: 0.25
  flap_limit_deg: 15.0
  flap_rate_limit_deg: 60.0
  flap_time_constant: 0.02
  pitch_limit_deg: 5.0
  pitch_rate_limit_deg: 30.0
  pitch_time_constant: 0.02
  scenario_set: train
  gusts:
    families:
    - 1cos
    - sharp
    - vonkarman
    weights: null
    random_sign: true
    sharp_amplitude:
    - 2.0
    - 15.0
    gradient:
    - 9.0
    - 107.0
    cs25_fraction:
    - 0.5
    - 1.0
    flight_profile_alleviation: 1.0
    sine_amplitude:
    - 1.0
    - 10.0
    sine_reduced_frequency:
    - 0.05
    - 0.5
    turbulence_fraction:
    - 0.1
    - 0.3
    turbulence_seed: null
    turbulence_seed_pool: 64
    vortex_peak_upwash:
    - 2.0
    - 15.0
    vortex_miss_distance:
    - 0.25
    - 2.0
    vortex_core_radius: 0.1
  gust_onset_chords: 0.5
  preview_distances:
  - 0.5
  - 1.0
  - 2.0
  n_taps: 0
  observation_noise: 0.0
  reward_cl: 1.0
  reward_cm: 0.01
  reward_effort: 0.001
  reward_rate: 0.001
  cl_limit: null
  termination_penalty: 10.0
  report_uncontrolled: false
eval:
  scenario_set: validation
  freq: 10000
  episodes: 36
  mach:
  - 0.3
  - 0.5
  - 0.7
checkpoint_freq: 50000
sources:
  config: configs/sac.yaml
  env_config: configs/env/cs25.yaml
resumed_from: null
versions:
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  numpy: 2.4.6
train_wall_time_s: 831.864
