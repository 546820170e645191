# CrowdNav (Chen et al. 2019): 5 ORCA humans on a 4 m circle, invisible robot.
time_step: 0.25
# CrowdNav configures 25 s but ends episodes once elapsed time reaches time_limit - 1 s.
time_limit: 24.0
scenario: {type: circle_crossing, num_humans: 5, circle_radius: 4.0}
human_model: {type: orca, neighbor_dist: 10, max_neighbors: 10, time_horizon: 5, time_horizon_obst: 5, radius_margin: 0.01}
robot: {radius: 0.3, v_pref: 1.0, visible: false, kinematics: {type: holonomic}}
