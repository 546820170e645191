# Study part (c): success, collisions, intrusions and time to goal against crowd size in the group
# setting (group_strict: walking groups under social force, strict intrusion), for the scripted and
# learned policies, evaluation only. The circle grows with the crowd so that everyone can start on
# it (3 groups per 10 humans), and the time limit with the crossing's length.
#
# Three trained seeds per learned policy, made before this sweep (paths relative to the repository):
# - sarl: `crowdnav train --policy sarl --preset fresh --set seed=K --out runs/sarl_fresh_seedK`
#   for K = 0, 1, 2 (5 humans, no groups, as CrowdNav trains);
# - ppo and ppo_group: the 10-human cells (3 groups, group_strict) of the state study,
#   `crowdnav sweep experiments/study/state.yaml --out runs/study_state`;
# - lm_sarl: seed 0 is the shipped model (`crowdnav train --policy lm_sarl --preset paper`), seeds 1
#   and 2 `crowdnav train --policy lm_sarl --preset paper --set seed=K --out runs/lm_sarl_paper_seedK`
#   (5 humans, no groups; about 2 hours a seed on one core here).
# ORCA and social force are deterministic: one run each.
# Run: crowdnav sweep experiments/study/scaling.yaml --out runs/study_scaling_lm_seeds --workers 2
policy: orca
evaluate: {preset: group_strict, episodes: 100}
grid:
  agent:
    - {policy: orca}
    - {policy: social_force}
    - {policy: sarl, seed: 0, model: runs/sarl_fresh_seed0}
    - {policy: sarl, seed: 1, model: runs/sarl_fresh_seed1}
    - {policy: sarl, seed: 2, model: runs/sarl_fresh_seed2}
    - {policy: lm_sarl, seed: 0, model: src/crowdnav/policies/pretrained/lm_sarl.pt}
    - {policy: lm_sarl, seed: 1, model: runs/lm_sarl_paper_seed1}
    - {policy: lm_sarl, seed: 2, model: runs/lm_sarl_paper_seed2}
    - {policy: ppo, seed: 0, model: runs/study_state/cells/policy=ppo_seed=0_num_humans=10_num_groups=3-f097e287/train}
    - {policy: ppo, seed: 1, model: runs/study_state/cells/policy=ppo_seed=1_num_humans=10_num_groups=3-c6a2e7b3/train}
    - {policy: ppo, seed: 2, model: runs/study_state/cells/policy=ppo_seed=2_num_humans=10_num_groups=3-d614d82b/train}
    - {policy: ppo_group, seed: 0, model: runs/study_state/cells/policy=ppo_group_seed=0_num_humans=10_num_groups=3-55daa448/train}
    - {policy: ppo_group, seed: 1, model: runs/study_state/cells/policy=ppo_group_seed=1_num_humans=10_num_groups=3-fffb00e5/train}
    - {policy: ppo_group, seed: 2, model: runs/study_state/cells/policy=ppo_group_seed=2_num_humans=10_num_groups=3-89bb24e7/train}
  crowd:
    - {env.scenario.num_humans: 5, env.scenario.num_groups: 1, env.scenario.circle_radius: 5.0, env.time_limit: 30.0}
    - {env.scenario.num_humans: 10, env.scenario.num_groups: 3, env.scenario.circle_radius: 5.0, env.time_limit: 30.0}
    - {env.scenario.num_humans: 20, env.scenario.num_groups: 6, env.scenario.circle_radius: 7.0, env.time_limit: 40.0}
    - {env.scenario.num_humans: 30, env.scenario.num_groups: 9, env.scenario.circle_radius: 9.0, env.time_limit: 50.0}
    - {env.scenario.num_humans: 50, env.scenario.num_groups: 15, env.scenario.circle_radius: 14.0, env.time_limit: 70.0}
