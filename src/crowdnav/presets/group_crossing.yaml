# Walking groups (GroupNav-style): 3 groups of 2-4 plus lone walkers, social force with groups.
time_step: 0.25
time_limit: 30.0
scenario: {type: group_crossing, num_humans: 10, num_groups: 3, circle_radius: 5.0}
human_model: {type: social_force}
robot: {visible: true}
