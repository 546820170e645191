# Real pedestrians: 20 s windows of the ETH/UCY scene zara2, people replayed on their recorded
# tracks with their labelled walking groups; entering a group's space ends
# the episode, as in group_strict. --set human_model=social_force (or orca) makes them react.
time_step: 0.25
time_limit: 20.0
# Without walls: zara02's map.xml is zara01's file, which does not fit zara02's coordinates (22 of
# its 9333 recorded steps cross a line, and the robot's crossing runs into one).
scenario: {type: recorded, scene: zara2, window: 20.0, walls: false}
human_model: {type: replay}
robot: {visible: true}
termination: {type: groups, intrusion: end}
