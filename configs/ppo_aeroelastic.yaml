# PPO on the elastic section's gust-load-alleviation task (rl-baselines3-zoo layout, keyed by the
# env id: agents/train.py builds the env from gustenv.envs.presets.aeroelastic_config, the
# reference section at M = 0.5, 5000 m, below its flutter speed). The reward prices the bending
# and torsion spring loads, the flap travel and rate (not the lift). Same network and schedule as
# configs/ppo.yaml; see that file for the choice of each setting.
gustenv/AeroelasticGustAlleviation-v0:
  n_envs: 16
  n_timesteps: !!float 5e5
  policy: MlpPolicy
  # the observation has accelerations and strains but no rates: for an oscillating mode the
  # acceleration is in phase with the displacement, so a policy of one observation cannot
  # add damping (a velocity feedback); the last 4 observations carry the phase
  frame_stack: 4
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  n_steps: 256             # per env: 16 x 256 = 4096 transitions per update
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
  env_kwargs:
    episode_steps: 400     # 40 chords: a 1-cos gust of H up to about 37 m passes completely
