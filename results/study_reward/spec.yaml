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
  seed:
  - 0
  - 1
  - 2
  reward:
  - train.reward:
      type: crowdnav
  - train.reward:
      type: progress
      c_disc: 0.5
  - train.reward:
      type: progress
      c_disc: 1.0
  - train.reward:
      type: progress
      c_disc: 2.0
  - train.reward:
      type: smooth_avoid
      c_avoid: 0.02
  - train.reward:
      type: smooth_avoid
      c_avoid: 0.05
  - train.reward:
      type: smooth_avoid
      c_avoid: 0.1
cells: []
