# Real pedestrians: 20 s windows of the ETH/UCY scene eth, people replayed on their recorded
# tracks with their labelled walking groups and the scene's walls; entering a group's space ends
# the episode, as in group_strict. --set human_model=social_force (or orca) makes them react.
time_step: 0.25
time_limit: 20.0
scenario: {type: recorded, scene: eth, window: 20.0}
human_model: {type: replay}
robot: {visible: true}
termination: {type: groups, intrusion: end}
