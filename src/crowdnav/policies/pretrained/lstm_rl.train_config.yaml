# The training config stored inside lstm_rl.pt (its info['train_config']); the run's metrics.csv
# was not kept when the model shipped. Selected model: episodes=3500, phase=rl, val_success=0.99, val_collision=0.0, val_return=0.28363815039297724, val_time_to_goal=11.436868686868687
policy: lstm_rl
env_preset: crowdnav
env_overrides: {}
train_humans: null
seed: 0
il_episodes: 3000
il_epochs: 10
il_learning_rate: 0.01
il_safety_space: 0.15
lookahead: simulator
rl_episodes: 5000
rl_learning_rate: 0.001
batch_size: 100
batches_per_episode: 10
capacity: 100000
epsilon_start: 0.5
epsilon_end: 0.1
epsilon_decay_episodes: 2000
target_update_episodes: 50
val_every_episodes: 500
val_episodes: 100
envs: 25
checkpoint_every_episodes: 500
