crowdnav_version: 0.1.0
ppo_config:
  policy: ppo
  env_preset: group_strict
  env_overrides:
    scenario.num_humans: 10
    scenario.num_groups: 3
  reward:
    type: progress
  action_type: discrete
  seed: 0
  num_envs: 64
  total_steps: 1500000
  n_steps: 64
  batch_size: 1024
  n_epochs: 4
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
  net_arch:
  - 64
  - 64
  val_every_steps: 100000
  val_episodes: 100
  curriculum: []
  torch_threads: 1
target_setting:
  time_step: 0.25
  time_limit: 30.0
  gamma: 0.9
  scenario:
    type: group_crossing
    num_humans: 10
    circle_radius: 5.0
    human_radius: 0.3
    human_v_pref: 1.0
    randomize_attributes: false
    spawn_clearance: 0.2
    num_groups: 3
  human_model:
    type: social_force
    relaxation_time: 0.5
    repulsion_strength: 2.1
    repulsion_range: 0.3
    step_time: 2.0
    interaction_range: 4.0
    wall_strength: 10.0
    wall_range: 0.2
    fov_half_angle: 100.0
    out_of_view_factor: 0.5
    max_speed_factor: 1.3
    group_gaze: 4.0
    group_cohesion: 3.0
    group_repulsion: 1.0
    group_repulsion_dist: 0.55
    group_vision_half_angle: 90.0
  robot:
    radius: 0.3
    v_pref: 1.0
    visible: true
    kinematics:
      type: holonomic
  reward:
    type: crowdnav
    success: 1.0
    collision: -0.25
    discomfort_dist: 0.2
    discomfort_factor: 0.5
  termination:
    type: groups
    intrusion: end
  discomfort_dist: 0.2
  splits:
    val: 100
    test: 500
  humans_regoal: false
