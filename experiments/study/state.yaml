# Study part (a): PPO on the full per-human state against the reduced group state, at 5, 10 and
# 20 humans, 3 seeds each, in group_strict. Each cell trains PPO (1.5M env steps, the default
# preset) and evaluates its best model on 200 strict test cases.
# Run: crowdnav sweep experiments/study/state.yaml --out runs/study_state [--ray auto]
policy: ppo_group
train: {preset: default}
evaluate: {preset: group_strict, episodes: 200}
grid:
  policy: [ppo, ppo_group]
  seed: [0, 1, 2]
  crowd:
    - {env.scenario.num_humans: 5, env.scenario.num_groups: 1}
    - {env.scenario.num_humans: 10, env.scenario.num_groups: 3}
    - {env.scenario.num_humans: 20, env.scenario.num_groups: 6, env.scenario.circle_radius: 10.0}
