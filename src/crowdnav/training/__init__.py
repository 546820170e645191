"""Training: imitation of ORCA and TD learning of value networks, PPO through Stable-Baselines3,
curricula, checkpoints and run logs."""
