# PPO on flutter suppression (rl-baselines3-zoo layout, keyed by the env id: agents/train.py
# builds the env from gustenv.envs.presets.flutter_suppression_config, the reference section at
# 1.1 times its flutter speed, where zero action diverges). An episode ends (penalty 10) when
# |h| > 0.3 m or |alpha| > 5 deg. The episodes are the preset's 3 s (about 3200 control steps):
# from the light turbulence of the task, the open loop needs about 1100 steps to reach a limit
# at 1.1 U_F, so shorter training episodes would end before the instability shows.
gustenv/FlutterSuppression-v0:
  n_envs: 16
  n_timesteps: !!float 3e5  # the linear decay over 3e5 steps settles; 1e6 steps wandered (no seed held)
  policy: MlpPolicy
  # the observation has accelerations and strains but no rates: for an oscillating mode the
  # acceleration is in phase with the displacement, so a policy of one observation cannot
  # add damping (a velocity feedback); the last 4 observations carry the phase
  frame_stack: 4
  normalize: "{'norm_obs': True, 'norm_reward': True}"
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
  policy_kwargs: "dict(log_std_init=-2.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
