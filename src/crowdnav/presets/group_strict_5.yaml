# The strict group setting with 5 humans in 1 walking groups of 2-4 (a rung of the crowd-size
# ladder: the circle and the time limit grow with the crowd), social force, visible robot;
# entering a group's space ends the episode as a failure.
time_step: 0.25
time_limit: 30.0
scenario: {type: group_crossing, num_humans: 5, num_groups: 1, circle_radius: 5.0}
human_model: {type: social_force}
robot: {visible: true}
termination: {type: groups, intrusion: end}
