# CrowdNav's square crossing test setting: 5 ORCA humans crossing a 10 m square.
time_step: 0.25
time_limit: 24.0  # CrowdNav's 25 s limit minus its 1 s early stop
scenario: {type: square_crossing, num_humans: 5, square_width: 10.0}
human_model: {type: orca}
robot: {visible: false}
