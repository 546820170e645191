# Study part (c): success, collisions, intrusions and time to goal against crowd size in the group
# setting (group_strict: walking groups under social force, strict intrusion), for the scripted and
# shipped policies, evaluation only. The circle grows with the crowd so that everyone can start on
# it (3 groups per 10 humans), and the time limit with the crossing's length.
# Run: crowdnav sweep benchmarks/study/scaling.yaml --out runs/study_scaling --workers 2
policy: orca
evaluate: {preset: group_strict, episodes: 100}
grid:
  policy: [orca, social_force, sarl, lm_sarl, ppo, ppo_group]
  crowd:
    - {env.scenario.num_humans: 5, env.scenario.num_groups: 1, env.scenario.circle_radius: 5.0, env.time_limit: 30.0}
    - {env.scenario.num_humans: 10, env.scenario.num_groups: 3, env.scenario.circle_radius: 5.0, env.time_limit: 30.0}
    - {env.scenario.num_humans: 20, env.scenario.num_groups: 6, env.scenario.circle_radius: 7.0, env.time_limit: 40.0}
    - {env.scenario.num_humans: 30, env.scenario.num_groups: 9, env.scenario.circle_radius: 9.0, env.time_limit: 50.0}
    - {env.scenario.num_humans: 50, env.scenario.num_groups: 15, env.scenario.circle_radius: 14.0, env.time_limit: 70.0}
