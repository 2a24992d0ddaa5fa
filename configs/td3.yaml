# TD3 on the gust-alleviation env (rl-baselines3-zoo layout). noise_type / noise_std build the
# action noise as in the zoo ("normal" or "ornstein-uhlenbeck", std in action units [-]); the other
# keys besides n_envs, n_timesteps, policy, normalize, policy_kwargs and env_kwargs are passed to
# stable_baselines3.TD3.
gustenv/GustAlleviation-v0:
  n_envs: 6               # 2 per Mach number of configs/env/cs25.yaml
  n_timesteps: !!float 3e5
  policy: MlpPolicy
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  noise_type: normal
  noise_std: 0.1
  learning_rate: !!float 1e-3
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  tau: 0.005
  gamma: 0.98
  train_freq: 1
  gradient_steps: 3
  policy_kwargs: "dict(net_arch=[256, 256])"
  env_kwargs:
    episode_steps: 400
