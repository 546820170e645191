# Written by a rerun of `crowdnav train --policy lm_sarl --preset paper --out runs/lm_sarl_paper_rerun` on
# 2026-12-15 (stopped and resumed with --resume), whose best model is bit for bit the shipped
# lm_sarl.pt; its metrics.csv is lm_sarl.metrics.csv. Its seconds column is that rerun's clock on a
# machine shared with other trainings and paused at times for benchmarks, not a duration;
# lm_sarl.json has the original run's.
crowdnav_version: 0.1.0
train_config:
  policy: lm_sarl
  env_preset: crowdnav
  env_overrides: {}
  train_humans: null
  seed: 0
  il_episodes: 3000
  il_epochs: 50
  il_learning_rate: 0.01
  il_safety_space: 0.15
  lookahead: simulator
  local_map_layout: channels
  rl_episodes: 10000
  rl_learning_rate: 0.001
  batch_size: 100
  batches_per_episode: 100
  capacity: 100000
  fresh_targets: false
  epsilon_start: 0.5
  epsilon_end: 0.1
  epsilon_decay_episodes: 4000
  target_update_episodes: 50
  val_every_episodes: 1000
  val_episodes: 100
  envs: 10
  checkpoint_every_episodes: 500
  torch_threads: 1
train_setting:
  time_step: 0.25
  time_limit: 24.0
  gamma: 0.9
  scenario:
    type: circle_crossing
    num_humans: 5
    circle_radius: 4.0
    human_radius: 0.3
    human_v_pref: 1.0
    randomize_attributes: false
    spawn_clearance: 0.2
  human_model:
    type: orca
    neighbor_dist: 10.0
    max_neighbors: 10
    time_horizon: 5.0
    time_horizon_obst: 5.0
    radius_margin: 0.01
  robot:
    radius: 0.3
    v_pref: 1.0
    visible: false
    kinematics:
      type: holonomic
  reward:
    type: crowdnav
    success: 1.0
    collision: -0.25
    discomfort_dist: 0.2
    discomfort_factor: 0.5
  termination:
    type: crowdnav
  discomfort_dist: 0.2
  splits:
    val: 100
    test: 500
  humans_regoal: false
eval_setting:
  time_step: 0.25
  time_limit: 24.0
  gamma: 0.9
  scenario:
    type: circle_crossing
    num_humans: 5
    circle_radius: 4.0
    human_radius: 0.3
    human_v_pref: 1.0
    randomize_attributes: false
    spawn_clearance: 0.2
  human_model:
    type: orca
    neighbor_dist: 10.0
    max_neighbors: 10
    time_horizon: 5.0
    time_horizon_obst: 5.0
    radius_margin: 0.01
  robot:
    radius: 0.3
    v_pref: 1.0
    visible: false
    kinematics:
      type: holonomic
  reward:
    type: crowdnav
    success: 1.0
    collision: -0.25
    discomfort_dist: 0.2
    discomfort_factor: 0.5
  termination:
    type: crowdnav
  discomfort_dist: 0.2
  splits:
    val: 100
    test: 500
  humans_regoal: false
