# PPO on the gust-alleviation env (rl-baselines3-zoo layout: one file per algorithm, keyed by env id).
# Keys besides n_envs, n_timesteps, policy, normalize, policy_kwargs and env_kwargs are passed to
# stable_baselines3.PPO. Steps are control steps (0.1 chord each with the default dt and
# control_period); gamma 0.99 looks about 100 steps = 10 chords ahead, several gust transits.
gustenv/GustAlleviation-v0:
  n_envs: 18              # 6 per Mach number of configs/env/cs25.yaml
  n_timesteps: !!float 1e6
  policy: MlpPolicy
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  n_steps: 256            # per env: 18 x 256 = 4608 transitions per update
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4  # linear decay to 0: the policy settles instead of drifting late
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs: "dict(log_std_init=-2.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
  # training episodes of 400 control steps (40 chords) instead of the default ~1200 (1.5 s)
  env_kwargs:
    episode_steps: 400
