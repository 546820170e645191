# Study part (b): the training reward of group-aware PPO in group_strict: crowdnav against progress
# (eq. 4) against smooth_avoid (eq. 8), and sweeps of C_disc and C_avoid, 3 seeds each.
# Run: crowdnav sweep experiments/study/reward.yaml --out runs/study_reward [--ray auto]
policy: ppo_group
train: {preset: default}
evaluate: {preset: group_strict, episodes: 200}
grid:
  seed: [0, 1, 2]
  reward:
    - {train.reward: {type: crowdnav}}
    - {train.reward: {type: progress, c_disc: 0.5}}
    - {train.reward: {type: progress, c_disc: 1.0}}
    - {train.reward: {type: progress, c_disc: 2.0}}
    - {train.reward: {type: smooth_avoid, c_avoid: 0.02}}
    - {train.reward: {type: smooth_avoid, c_avoid: 0.05}}
    - {train.reward: {type: smooth_avoid, c_avoid: 0.1}}
