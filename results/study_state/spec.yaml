policy: ppo_group
train:
  preset: default
  set: {}
evaluate:
  preset: group_strict
  split: test
  episodes: 200
  set: {}
grid:
  policy:
  - ppo
  - ppo_group
  seed:
  - 0
  - 1
  - 2
  crowd:
  - env.scenario.num_humans: 5
    env.scenario.num_groups: 1
  - env.scenario.num_humans: 10
    env.scenario.num_groups: 3
  - env.scenario.num_humans: 20
    env.scenario.num_groups: 6
    env.scenario.circle_radius: 10.0
cells: []
