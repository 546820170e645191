# The group-navigation study's relaxed setting: group_strict, except that entering a group's
# space is only measured, never ends the episode.
time_step: 0.25
time_limit: 30.0
scenario: {type: group_crossing, num_humans: 10, num_groups: 3, circle_radius: 5.0}
human_model: {type: social_force}
robot: {visible: true}
termination: {type: groups, intrusion: ignore}
