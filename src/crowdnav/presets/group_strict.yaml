# The group-navigation study's strict setting: group_crossing (10 humans, 3 walking groups of 2-4,
# social force, visible robot), and entering a group's space ends the episode as a failure.
time_step: 0.25
time_limit: 30.0
scenario: {type: group_crossing, num_humans: 10, num_groups: 3, circle_radius: 5.0}
human_model: {type: social_force}
robot: {visible: true}
termination: {type: groups, intrusion: end}
