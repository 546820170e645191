# A 14 x 4 m corridor with walls; 6 ORCA humans walking both ways.
time_step: 0.25
time_limit: 30.0
scenario: {type: corridor, num_humans: 6, corridor_length: 14.0, corridor_width: 4.0}
human_model: {type: orca}
robot: {visible: true}
humans_regoal: true
