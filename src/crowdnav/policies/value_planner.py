"""One-step lookahead over the action lattice with a learned value network (CrowdNav's planner).

For every env and every candidate action at once: propagate the robot by the action and the
humans by a transition model (the simulator's true step, as CrowdNav's query_env, or constant
velocity), score reward(s, a) + gamma^(dt * v_pref) * V(s'), and take the best (or, with
probability epsilon, a random action). Each candidate's reward comes from the env's own step
context, termination rule and reward function (`crowdnav.sim`), with the humans' pre-step
velocities, so it is exactly what the env would pay.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import torch
from torch import nn

from crowdnav.envs.actions import holonomic_lattice
from crowdnav.envs.observation import HUMAN, ROBOT
from crowdnav.envs.rollout import Decision
from crowdnav.policies.base import alone_to_goal, robot_fields
from crowdnav.policies.features import joint_features
from crowdnav.policies.transition import TransitionModel, make_transition
from crowdnav.sim.rewards import RewardFn
from crowdnav.sim.step_context import step_context
from crowdnav.sim.termination import Termination


class Lookahead(NamedTuple):
    """The planner's view of one batched decision: every action's score and its parts."""

    scores: np.ndarray  # (E, A) reward + discounted next value of every action
    rewards: np.ndarray  # (E, A)
    values: np.ndarray  # (E, A) V(s') of every action
    attention: np.ndarray | None  # (E, N) attention over humans in the current state (SARL family)


def evaluate_states(network: nn.Module, robot: np.ndarray, humans: np.ndarray, mask: np.ndarray,
                    robots_per_crowd: int = 1) -> dict[str, torch.Tensor]:
    """Forward a batch of observation rows (B * robots_per_crowd, 9), (B, N, 5), (B, N) through
    the network (see `joint_features`)."""
    self_state, human_states = joint_features(robot, humans, mask, getattr(network, "local_map", None), robots_per_crowd)
    mask = np.repeat(mask, robots_per_crowd, axis=0) if robots_per_crowd > 1 else mask
    return network(torch.as_tensor(self_state, dtype=torch.float32),
                   torch.as_tensor(human_states, dtype=torch.float32), torch.as_tensor(mask))


class ValuePlanner:
    """Greedy one-step lookahead on a value network; holonomic robots, CrowdNav's 81 actions.

    Args:
        network: value network (CADRL, LSTMRL, SARL, LMSARL).
        time_step: seconds. gamma: discount per second at v_pref. reward_fn, termination: the env's.
        v_pref: the robot's preferred speed (m/s), which scales the lattice.
        epsilon: probability of a uniformly random action (training exploration).
        rng: generator for exploration.
        transition: how the humans' next state is predicted (see `crowdnav.policies.transition`);
            "simulator" reads the privileged observation (`privileged` is then true).
    """

    model_sha256: str | None = None  # the checksum of the model file it was loaded from

    def __init__(self, network: nn.Module, time_step: float, gamma: float, reward_fn: RewardFn,
                 termination: Termination, v_pref: float = 1.0, epsilon: float = 0.0,
                 rng: np.random.Generator | None = None, transition: str | TransitionModel = "constant_velocity") -> None:
        self.network = network
        self.transition: TransitionModel = make_transition(transition)
        self.time_step = time_step
        self.gamma = gamma
        self.reward_fn = reward_fn
        self.termination = termination
        self.actions = holonomic_lattice(v_pref)
        self.epsilon = epsilon
        self.rng = rng or np.random.default_rng(0)

    @property
    def privileged(self) -> bool:
        """Whether the planner needs the env's privileged observation."""
        return self.transition.privileged

    def lookahead(self, obs: dict[str, np.ndarray], with_attention: bool = False) -> Lookahead:
        """Scores of every action in every env; `with_attention` also weighs the current humans."""
        robot = robot_fields(obs)
        humans, mask = obs["humans"], obs["human_mask"].astype(bool)
        e, n = mask.shape
        a = len(self.actions)
        dt = self.time_step
        velocity = self.actions[None].repeat(e, axis=0)  # (E, A, 2)

        # Reward of every action: the env's step rules with the humans' current velocities.
        def rows(x: np.ndarray) -> np.ndarray:  # (E, ...) -> (E * A, ...), one row per candidate
            return np.repeat(x, a, axis=0)

        group = obs.get("human_group", np.full(mask.shape, -1))
        ctx = step_context(dt, rows(robot["position"]), velocity.reshape(-1, 2), rows(robot["radius"]),
                           rows(robot["goal"]), rows(humans[..., HUMAN.position]), rows(humans[..., HUMAN.velocity]),
                           rows(humans[..., HUMAN.radius]), rows(mask), rows(group),
                           np.zeros(e * a), None)
        rewards, _ = self.reward_fn(ctx, self.termination(ctx))
        end = ctx.robot_next_position.reshape(e, a, 2)

        # Next joint states, all actions of all envs in one forward pass.
        next_robot = np.repeat(obs["robot"], a, axis=0).copy()
        next_robot[:, ROBOT.position] = end.reshape(-1, 2)
        next_robot[:, ROBOT.velocity] = velocity.reshape(-1, 2)
        next_humans = self.transition.next_humans(obs, dt)
        # Slots no env fills (padding up to the setting's largest crowd) are left out of the
        # network's pass: it masks them anyway, and they can outnumber the humans present.
        filled = mask.any(axis=0)
        if not filled.all():
            humans, next_humans, mask = humans[:, filled], next_humans[:, filled], mask[:, filled]
        attention = None
        with torch.inference_mode():
            values = evaluate_states(self.network, next_robot, next_humans, mask, robots_per_crowd=a)["value"]
            if with_attention:
                now = evaluate_states(self.network, obs["robot"], humans, mask)
                if "attention" in now:
                    attention = np.zeros((e, n), dtype=np.float32)
                    attention[:, filled] = now["attention"].numpy()
        next_values = values.numpy().astype(np.float64).reshape(e, a)
        discount = self.gamma ** (dt * robot["v_pref"])[:, None]
        rewards = rewards.reshape(e, a)
        return Lookahead(rewards + discount * next_values, rewards, next_values, attention)

    def choose(self, look: Lookahead) -> np.ndarray:
        """Index (E,) of the chosen lattice action in each env: the best, or with probability
        epsilon a random one."""
        best = look.scores.argmax(axis=1)
        if self.epsilon > 0:
            explore = self.rng.random(best.shape[0]) < self.epsilon
            best = np.where(explore, self.rng.integers(0, len(self.actions), best.shape[0]), best)
        return best

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The best lattice action of each env (or a random one with probability epsilon)."""
        return alone_to_goal(obs, self.actions[self.choose(self.lookahead(obs))])

    def decide(self, obs: dict[str, np.ndarray]) -> tuple[np.ndarray, Decision]:
        """`act`, with the chosen actions' scores and the attention over the current humans."""
        look = self.lookahead(obs, with_attention=True)
        chosen = self.choose(look)
        actions = alone_to_goal(obs, self.actions[chosen])
        return actions, Decision(look.scores[np.arange(len(chosen)), chosen], look.attention)

