crowdnav_version: 0.1.0
predictor_config:
  presets:
  - crowdnav
  - group_relaxed
  - group_strict
  episodes: 300
  val_episodes: 50
  hidden: 64
  epochs: 30
  batch_size: 256
  learning_rate: 0.001
  seed: 0
