algo: ppo
env_id: gustenv/FlutterSuppression-v0
seed: 0
timesteps: 300000
num_timesteps: 303104
status: finished
n_envs: 16
device: cpu
policy: MlpPolicy
normalize:
  norm_obs: true
  norm_reward: true
policy_kwargs: dict(log_std_init=-2.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))
hyperparameters:
  frame_stack: 4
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
  mach: 0.66
  chord: 2.0
  altitude: 5000.0
  speed_of_sound: null
  airspeed: null
  fidelity: rom
  n_panels: 40
  dt: 0.025
  control_period: 4
  episode_duration: 3.0
  episode_steps: null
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
    - 0.02
    - 0.05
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
  reward_cl: 0.0
  reward_cm: 0.0
  reward_effort: 0.01
  reward_rate: 0.001
  cl_limit: null
  termination_penalty: 10.0
  report_uncontrolled: false
  structure:
    mass_ratio: 64.86275571310344
    elastic_axis: -0.2
    static_unbalance: 0.2
    radius_of_gyration: 0.5
    frequency_ratio: 0.4
    zeta_h: 0.0
    zeta_alpha: 0.0
    pitch_frequency: 9.839
    semichord: 1.0
    mass_per_span: 150.0
  reward_bending: 1.0
  reward_torsion: 1.0
  reward_kinetic: 1.0
  accelerometers:
  - 0.1
  - 0.9
  max_plunge: 0.3
  max_pitch_deg: 5.0
eval:
  scenario_set: validation
  freq: 50000
  episodes: 4
  episodes_per_mach: 4
  mach:
  - 0.66
checkpoint_freq: 50000
sources:
  config: configs/ppo_flutter.yaml
  env_config: ''
resumed_from: null
versions:
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  numpy: 2.4.6
train_wall_time_s: 93.923
