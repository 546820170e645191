policy: orca
train: null
evaluate:
  preset: group_strict
  split: test
  episodes: 100
  set: {}
grid:
  policy:
  - orca
  - social_force
  - sarl
  - lm_sarl
  - ppo
  - ppo_group
  crowd:
  - env.scenario.num_humans: 5
    env.scenario.num_groups: 1
    env.scenario.circle_radius: 5.0
    env.time_limit: 30.0
  - env.scenario.num_humans: 10
    env.scenario.num_groups: 3
    env.scenario.circle_radius: 5.0
    env.time_limit: 30.0
  - env.scenario.num_humans: 20
    env.scenario.num_groups: 6
    env.scenario.circle_radius: 7.0
    env.time_limit: 40.0
  - env.scenario.num_humans: 30
    env.scenario.num_groups: 9
    env.scenario.circle_radius: 9.0
    env.time_limit: 50.0
  - env.scenario.num_humans: 50
    env.scenario.num_groups: 15
    env.scenario.circle_radius: 14.0
    env.time_limit: 70.0
cells: []
