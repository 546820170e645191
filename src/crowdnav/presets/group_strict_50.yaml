# The strict group setting with 50 humans in 15 walking groups of 2-4 (a rung of the crowd-size
# ladder: the circle and the time limit grow with the crowd), social force, visible robot;
# entering a group's space ends the episode as a failure.
time_step: 0.25
time_limit: 70.0
scenario: {type: group_crossing, num_humans: 50, num_groups: 15, circle_radius: 14.0}
human_model: {type: social_force}
robot: {visible: true}
termination: {type: groups, intrusion: end}
