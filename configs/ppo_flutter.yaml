# PPO on flutter suppression (rl-baselines3-zoo layout, keyed by the env id: agents/train.py
# builds the env from gustenv.envs.presets.flutter_suppression_config, the reference section at
# 1.1 times its flutter speed, where zero action diverges). An episode ends (penalty 10) when
# |h| > 0.3 m or |alpha| > 5 deg, so the first thing learned is to stay alive; gamma 0.995 looks
# about 200 steps (20 chords, several cycles of the flutter mode at about 0.08 chords^-1) ahead.
gustenv/FlutterSuppression-v0:
  n_envs: 16
  n_timesteps: !!float 5e5
  policy: MlpPolicy
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
  env_kwargs:
    episode_steps: 1000      # about 1 s at M = 0.66: some 8 cycles of the flutter mode
