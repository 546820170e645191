# The training config stored inside sarl.pt (its info['train_config']); the run's metrics.csv
# was not kept when the model shipped. Selected model: episodes=10000, phase=rl, val_success=1.0, val_collision=0.0, val_return=0.33330523593448896, val_time_to_goal=10.6375
policy: sarl
env_preset: crowdnav
env_overrides: {}
train_humans: null
seed: 0
il_episodes: 3000
il_epochs: 50
il_learning_rate: 0.01
il_safety_space: 0.15
lookahead: simulator
local_map_layout: channels
rl_episodes: 10000
rl_learning_rate: 0.001
batch_size: 100
batches_per_episode: 100
capacity: 100000
fresh_targets: false
epsilon_start: 0.5
epsilon_end: 0.1
epsilon_decay_episodes: 4000
target_update_episodes: 50
val_every_episodes: 1000
val_episodes: 100
envs: 10
checkpoint_every_episodes: 500
