algo: ppo
env_id: gustenv/GustAlleviation-v0
seed: 0
timesteps: 1000000
num_timesteps: 1004544
status: finished
n_envs: 18
device: cpu
policy: MlpPolicy
normalize:
  norm_obs: true
  norm_reward: true
policy_kwargs: dict(log_std_init=-2.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))
hyperparameters:
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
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
  air_data: false
  reward_cl: 1.0
  reward_cm: 0.01
  reward_effort: 0.001
  reward_rate: 0.001
  cl_limit: null
  termination_penalty: 10.0
  report_uncontrolled: false
  structure: null
  reward_bending: 1.0
  reward_torsion: 1.0
  accelerometers:
  - 0.1
  - 0.9
  max_plunge: null
  max_pitch_deg: null
eval:
  scenario_set: validation
  freq: 50000
  episodes: 12
  episodes_per_mach: 4
  mach:
  - 0.3
  - 0.5
  - 0.7
checkpoint_freq: 50000
sources:
  config: configs/ppo.yaml
  env_config: configs/env/cs25.yaml
resumed_from: null
versions:
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  numpy: 2.4.6
train_wall_time_s: 610.449
