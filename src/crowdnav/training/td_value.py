"""Value-network training as CrowdNav does it: imitation of ORCA, then TD learning with replay.

Read top to bottom: `train` runs the imitation phase (ORCA demonstrations turned into discounted
returns, fitted by regression), then the RL phase (epsilon-greedy lookahead rollouts of many envs
in lockstep, TD targets from a target network, replayed SGD batches, periodic validation that
keeps the best network, and checkpoints from which an interrupted run resumes exactly).
"""

from __future__ import annotations

import copy
import logging
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml
from torch import nn
from tqdm.auto import tqdm

import crowdnav
from crowdnav.envs.observation import record_observations
from crowdnav.envs.rollout import episode_steps, rollout_env, run_batch, run_episodes
from crowdnav.policies import make_policy
from crowdnav.policies.features import ROBOT_DIM, joint_features
from crowdnav.policies.model_files import MODEL_FILE, save_atomic, save_model
from crowdnav.policies.networks import make_network
from crowdnav.policies.transition import make_transition
from crowdnav.policies.value_planner import ValuePlanner, evaluate_states
from crowdnav.presets import load_preset
from crowdnav.sim.config import SimConfig
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.outcome import outcome_kind
from crowdnav.sim.record import EpisodeRecord
from crowdnav.sim.scenarios import make_scenario
from crowdnav.sim.simulator import Components, make_reward, make_termination
from crowdnav.sim.splits import case_seed, random_train_seed
from crowdnav.training.checkpoint import read_checkpoint
from crowdnav.training.config import TrainConfig
from crowdnav.training.divergence import check_finite
from crowdnav.training.replay import Batch, ReplayMemory
from crowdnav.training.run_log import RunLog, validation_score
from crowdnav.training.targets import discounted_returns, td_targets

log = logging.getLogger(__name__)
CHECKPOINT_FILE = "checkpoint.pt"  # everything needed to resume


def sim_configs(config: TrainConfig) -> tuple[SimConfig, SimConfig]:
    """(training setting, validation setting): CADRL trains against fewer humans than it meets."""
    val = load_preset(config.env_preset, config.env_overrides)
    overrides = dict(config.env_overrides)
    if config.train_humans is not None:
        overrides["scenario.num_humans"] = config.train_humans
    return load_preset(config.env_preset, overrides), val


def record_features(network: nn.Module, record: EpisodeRecord) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The network's inputs of every state of a recorded episode: robot rows, human rows, mask."""
    obs = record_observations(record)
    mask = obs["human_mask"].astype(bool)
    robot, humans = joint_features(obs["robot"], obs["humans"], mask, getattr(network, "local_map", None))
    return robot, humans, mask


def next_state_values(target: nn.Module, record: EpisodeRecord) -> np.ndarray:
    """Target network values of s_1 ... s_T of one episode (T,), the last one unused."""
    obs = record_observations(record)
    with torch.no_grad():
        values = evaluate_states(target, obs["robot"][1:], obs["humans"][1:], obs["human_mask"][1:].astype(bool))
    return np.append(values["value"].numpy().astype(np.float64), 0.0)


def kept_in_memory(record: EpisodeRecord) -> bool:
    """Whether an episode's samples enter the memory: CrowdNav keeps those that end in success or
    collision and drops timeouts; an end another rule registers (a group intruded) is kept as a
    failure is."""
    kind = outcome_kind(record.outcome)
    return kind.ends_episode and not kind.truncation


def episode_samples(run: Run, record: EpisodeRecord, imitation: bool) -> Batch:
    """The T samples of one episode as the run's memory stores them.

    Imitation: the discounted return of each state. RL with CrowdNav's targets: r_t + discount *
    V_target(s_{t+1}) computed now; with fresh targets: r_t, s_{t+1} and the discount, so that the
    target is recomputed whenever the sample is drawn.
    """
    robot, humans, mask = record_features(run.network, record)
    if imitation:
        reward, discount = discounted_returns(record.reward, run.step_discount), np.zeros(record.steps)
    elif run.config.fresh_targets:
        reward, discount = record.reward, np.full(record.steps, run.step_discount)
        discount[-1] = 0.0  # kept episodes end by what happened, not by the clock
    else:
        reward, discount = td_targets(record.reward, next_state_values(run.target, record), run.step_discount), None
    if not run.config.fresh_targets:
        return Batch(robot, humans, mask, reward.astype(np.float32))

    def shifted(x: np.ndarray) -> np.ndarray:  # s_{t+1}; the last row is unused (discount 0)
        return np.concatenate([x[1:], x[-1:]])

    assert discount is not None
    return Batch(robot, humans, mask, reward.astype(np.float32), shifted(robot), shifted(humans), shifted(mask),
                 discount.astype(np.float32))


def sgd_step(network: nn.Module, optimizer: torch.optim.Optimizer, batch: Batch,
             target_network: nn.Module | None = None) -> float:
    """One regression step of V(s) on reward + discount * V_target(s') (just reward without next states)."""
    target = torch.from_numpy(batch.reward)
    if batch.discount is not None and batch.discount.any():  # imitation samples never bootstrap
        assert target_network is not None and batch.next_robot is not None
        with torch.no_grad():
            next_value = target_network(*(torch.from_numpy(x) for x in (batch.next_robot, batch.next_humans,
                                                                         batch.next_mask)))["value"]
        target = target + torch.from_numpy(batch.discount) * next_value
    value = network(*(torch.from_numpy(x) for x in (batch.robot, batch.humans, batch.mask)))["value"]
    loss = nn.functional.mse_loss(value, target)
    optimizer.zero_grad()
    if not torch.isfinite(loss):
        check_finite(network, float(loss.item()))
    loss.backward()
    optimizer.step()
    return float(loss.item())


def make_planner(network: nn.Module, config: SimConfig, components: Components, lookahead: str,
                 rng: np.random.Generator | None = None) -> ValuePlanner:
    """The lookahead planner on `network`, scoring with the run's reward and termination."""
    return ValuePlanner(network, config.time_step, config.gamma, components.reward or make_reward(config),
                        components.termination or make_termination(config), config.robot.v_pref, rng=rng,
                        transition=make_transition(lookahead, config))


def validate(network: nn.Module, config: SimConfig, episodes: int, lookahead: str,
             components: Components | None = None) -> dict[str, float]:
    """Greedy lookahead on the first `episodes` validation cases."""
    components = components or Components()
    planner = make_planner(network, config, components, lookahead)
    seeds = [case_seed(config.splits, "val", k) for k in range(episodes)]
    records = run_episodes(config, lambda: planner, seeds, batch_size=episodes, progress=False, components=components)
    metrics = [episode_metrics(r, config.gamma, config.discomfort_dist) for r in records]
    success = [m.time for m in metrics if m.outcome == "success"]
    return {
        "val_success": len(success) / len(metrics),
        "val_collision": sum(m.outcome == "collision" for m in metrics) / len(metrics),
        "val_return": float(np.mean([m.discounted_return for m in metrics])),
        "val_time_to_goal": float(np.mean(success)) if success else float("nan"),
    }


class Run:
    """Everything a training run holds, saved whole in checkpoints."""

    def __init__(self, config: TrainConfig, components: Components | None = None) -> None:
        self.config = config
        self.components = components or Components()
        self.train_sim, self.val_sim = sim_configs(config)
        self.rng = np.random.default_rng(config.seed)
        with torch.random.fork_rng(devices=[]):  # seed the weights without touching the caller's torch RNG
            torch.manual_seed(config.seed)
            self.network = make_network(config.policy, **config.network_options())
        self.target = copy.deepcopy(self.network)
        probe = joint_features(np.zeros((1, 9)), np.zeros((1, 1, 5)), np.ones((1, 1), bool),
                               getattr(self.network, "local_map", None))[1]
        scenario = self.components.scenario or make_scenario(self.train_sim.scenario, self.train_sim.robot)
        max_humans = scenario.max_humans
        self.memory = ReplayMemory(config.capacity, max(max_humans, 1), ROBOT_DIM, probe.shape[-1],
                                   with_next_states=config.fresh_targets)
        self.optimizer = torch.optim.SGD(self.network.parameters(), lr=config.il_learning_rate, momentum=0.9)
        self.phase, self.episodes, self.best, self.seconds = "il", 0, -math.inf, 0.0

    def state_dict(self) -> dict[str, Any]:
        """Where the run stands, as plain values and arrays (for the checkpoint)."""
        return {"network": self.network.state_dict(), "target": self.target.state_dict(),
                "optimizer": self.optimizer.state_dict(), "memory": self.memory.state_dict(),
                "rng": self.rng.bit_generator.state,
                "phase": self.phase, "episodes": self.episodes, "best": self.best, "seconds": self.seconds,
                "config": self.config.model_dump()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Put the run back where `state_dict` left it."""
        # Re-validating fills fields added since the checkpoint was written with their defaults.
        # rl_episodes may differ: a longer run plays the same first episodes (exactly so when the
        # shorter length is a multiple of envs, since a last partial rollout drops episodes).
        saved = TrainConfig(**state["config"]).model_copy(update={"rl_episodes": self.config.rl_episodes})
        if saved != self.config:
            raise ValueError("the checkpoint was written with another training config; start a new run "
                             "directory or pass the same options (only rl_episodes may differ)")
        if state["episodes"] > self.config.rl_episodes:
            raise ValueError(f"the checkpoint is past rl_episodes={self.config.rl_episodes} "
                             f"({state['episodes']} episodes done)")
        self.network.load_state_dict(state["network"])
        self.target.load_state_dict(state["target"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.memory.load_state_dict(state["memory"])
        self.rng.bit_generator.state = state["rng"]
        self.phase, self.episodes, self.best, self.seconds = (state[k] for k in ("phase", "episodes", "best", "seconds"))

    @property
    def step_discount(self) -> float:
        """The discount of one step at v_pref."""
        c = self.train_sim
        return c.gamma ** (c.time_step * c.robot.v_pref)


def write_run_files(out: Path, run: Run) -> None:
    """The run's train_config.yaml."""
    info = {"crowdnav_version": crowdnav.__version__, "train_config": run.config.model_dump(mode="json"),
            "train_setting": run.train_sim.model_dump(mode="json"), "eval_setting": run.val_sim.model_dump(mode="json")}
    (out / "train_config.yaml").write_text(yaml.safe_dump(info, sort_keys=False))


def imitation_phase(run: Run, out: Path, run_log: RunLog, progress: bool) -> None:
    """Fit the network to the discounted returns of ORCA's demonstrations (resumable)."""
    start = time.perf_counter()
    c, sim = run.config, run.train_sim
    demonstrator = make_policy("orca", sim, c.il_safety_space)
    seeds = [random_train_seed(run.rng, sim.splits) for _ in range(c.il_episodes)]
    records = run_episodes(sim, lambda: demonstrator, seeds, batch_size=100, progress=progress,
                           components=run.components)
    for record in records:
        if kept_in_memory(record):
            run.memory.push(episode_samples(run, record, imitation=True))
    loss = math.nan
    if run.memory.size:
        batches = max(1, run.memory.size // c.batch_size)
        for _ in tqdm(range(c.il_epochs), desc="imitation epochs", disable=not progress):
            loss = float(np.mean([sgd_step(run.network, run.optimizer, run.memory.sample(run.rng, c.batch_size),
                                           run.target) for _ in range(batches)]))
    run.target.load_state_dict(run.network.state_dict())
    run.phase = "rl"
    for group in run.optimizer.param_groups:
        group["lr"] = c.rl_learning_rate
    run.seconds += time.perf_counter() - start
    row = {"phase": "il", "episodes": 0, "loss": loss, **validate(run.network, run.val_sim, c.val_episodes, c.lookahead, run.components)}
    keep_best(run, out, row)
    run_log.append(row | {"seconds": round(run.seconds, 1)})


def keep_best(run: Run, out: Path, row: dict[str, Any]) -> None:
    """Save the network when validation beats the best so far (success first, then return)."""
    check_finite(run.network)
    score = validation_score(row)
    if score > run.best:
        run.best = score
        # The planner scores each step by the reward the values are learned with, wherever it is evaluated.
        save_model(out / MODEL_FILE, run.config.policy, run.network,
                   {"episodes": run.episodes, "phase": row["phase"], **{k: v for k, v in row.items() if k.startswith("val_")},
                    "train_config": run.config.model_dump(mode="json"),
                    "planner_reward": run.train_sim.reward.model_dump(mode="json")}, run.config.network_options())


def crossed(before: int, after: int, every: int) -> bool:
    """Whether a multiple of `every` lies in (before, after]."""
    return after // every > before // every


def rl_phase(run: Run, out: Path, run_log: RunLog, progress: bool, stop_after: int | None) -> None:
    """TD learning from the planner's own episodes, validating and checkpointing as it goes (resumable)."""
    c, sim = run.config, run.train_sim
    planner = make_planner(run.network, sim, run.components, c.lookahead, rng=run.rng)
    env = rollout_env(sim, c.envs, planner, run.components)
    bar = tqdm(total=c.rl_episodes, initial=run.episodes, desc="RL episodes", disable=not progress)
    losses: list[float] = []
    while run.episodes < c.rl_episodes:
        start = time.perf_counter()
        fraction = min(1.0, run.episodes / c.epsilon_decay_episodes)
        planner.epsilon = c.epsilon_start + (c.epsilon_end - c.epsilon_start) * fraction
        count = min(c.envs, c.rl_episodes - run.episodes)
        seeds = [random_train_seed(run.rng, sim.splits) for _ in range(c.envs)]
        run.network.eval()
        records = run_batch(env, planner, seeds, episode_steps(sim))[:count]
        run.network.train()
        for record in records:
            if kept_in_memory(record):
                run.memory.push(episode_samples(run, record, imitation=False))
        if run.memory.size:
            losses += [sgd_step(run.network, run.optimizer, run.memory.sample(run.rng, c.batch_size), run.target)
                       for _ in range(c.batches_per_episode * count)]
        before, run.episodes = run.episodes, run.episodes + count
        run.seconds += time.perf_counter() - start
        bar.update(count)
        if crossed(before, run.episodes, c.target_update_episodes):
            run.target.load_state_dict(run.network.state_dict())
        if crossed(before, run.episodes, c.val_every_episodes) or run.episodes >= c.rl_episodes:
            row = {"phase": "rl", "episodes": run.episodes, "loss": float(np.mean(losses)) if losses else math.nan,
                   "epsilon": planner.epsilon, **validate(run.network, run.val_sim, c.val_episodes, c.lookahead, run.components)}
            losses = []
            keep_best(run, out, row)
            run_log.append(row | {"seconds": round(run.seconds, 1)})
            bar.set_postfix(val_success=row["val_success"])
        if crossed(before, run.episodes, c.checkpoint_every_episodes) or run.episodes >= c.rl_episodes:
            save_atomic(run.state_dict(), out / CHECKPOINT_FILE)
        if stop_after is not None and run.episodes >= stop_after:
            break
    bar.close()


def train(config: TrainConfig, out_dir: str | Path, resume: bool = False, progress: bool = True,
          stop_after: int | None = None, tensorboard: bool = False, components: Components | None = None) -> Path:
    """Train a value network into `out_dir` (model.pt, checkpoint.pt, metrics.csv, train_config.yaml).

    Args:
        resume: continue from `out_dir/checkpoint.pt` (the same config is required, except that
            rl_episodes may change, e.g. to train a finished run longer); a run killed before its
            first checkpoint starts again from the beginning.
        stop_after: stop (after checkpointing) once this many RL episodes are done, as an
            interruption would; a later `resume=True` call continues the same run.
        tensorboard: also log the validation rows to `out_dir/tensorboard`.
        components: simulator components passed from Python, used in every rollout and validation.

    Returns:
        The path of the best model.
    """
    out = Path(out_dir)
    run = Run(config, components)  # before any file is written: a config that cannot run leaves nothing
    checkpoint = out / CHECKPOINT_FILE
    resumed = resume and checkpoint.exists()
    if resumed:
        run.load_state_dict(read_checkpoint(checkpoint))
        log.info("resumed %s at %d RL episodes", out, run.episodes)
    elif not resume and (checkpoint.exists() or (out / "metrics.csv").exists()):
        raise ValueError(f"{out} already holds a training run: pass --resume to continue it or pick a new --out")
    out.mkdir(parents=True, exist_ok=True)
    for name in (CHECKPOINT_FILE, MODEL_FILE):
        for stale in out.glob(f".{name}.*.tmp"):  # a save cut short by a kill
            stale.unlink()
    run_log = RunLog(out, tensorboard)
    # Rows logged after the checkpoint (or, with none, every row) are played again from there.
    run_log.keep_until(run.episodes if resumed else -1)
    write_run_files(out, run)
    threads = torch.get_num_threads()
    torch.set_num_threads(config.torch_threads)
    try:
        if run.phase == "il":
            imitation_phase(run, out, run_log, progress)
            save_atomic(run.state_dict(), checkpoint)
        rl_phase(run, out, run_log, progress, stop_after)
    finally:
        torch.set_num_threads(threads)
        run_log.close()
    return out / MODEL_FILE
