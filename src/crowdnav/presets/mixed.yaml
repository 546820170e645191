# CrowdNav's mixed training setting: a few standing or walking ORCA humans.
time_step: 0.25
time_limit: 24.0  # CrowdNav's 25 s limit minus its 1 s early stop
scenario: {type: mixed}
human_model: {type: orca}
robot: {visible: false}
