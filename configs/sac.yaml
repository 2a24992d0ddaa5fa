# SAC on the gust-alleviation env (rl-baselines3-zoo layout). Keys besides n_envs, n_timesteps,
# policy, normalize, policy_kwargs and env_kwargs are passed to stable_baselines3.SAC.
# Rewards are not normalised (off-policy: the replay buffer would hold stale scales).
gustenv/GustAlleviation-v0:
  n_envs: 6               # 2 per Mach number of configs/env/cs25.yaml
  n_timesteps: !!float 3e5
  policy: MlpPolicy
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  learning_rate: !!float 3e-4
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  tau: 0.02
  gamma: 0.98
  train_freq: 1           # one vector step = n_envs transitions
  gradient_steps: 3       # per vector step of 6 transitions
  ent_coef: auto
  policy_kwargs: "dict(net_arch=[256, 256])"
  env_kwargs:
    episode_steps: 400
