# The strict group setting across crowd sizes: each episode draws its crowd from the ladder of
# group_strict_5 ... group_strict_50 (and an empty world), its circle and time limit growing with
# the crowd (time_limit below: the longest rung's). What a policy that holds up as the crowd grows
# trains on.
time_step: 0.25
time_limit: 70.0
scenario: {type: crowd_sizes}
human_model: {type: social_force}
robot: {visible: true}
termination: {type: groups, intrusion: end}
splits: {val: 240, test: 500}  # validation sees every rung often enough to select on
