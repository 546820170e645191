"""Your own reward and human model, registered as any third-party package would, then evaluated.

A plugin package does the same from a module named in its `crowdnav.plugins` entry point
(`[project.entry-points."crowdnav.plugins"] mine = "my_package.components"`), so that the CLI,
the Python API and sweep workers all see the components; here they are registered in-process.
Run: python examples/custom_components.py [--episodes 20]
"""

from __future__ import annotations

import argparse
from typing import Literal

import numpy as np

from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.humans import HUMAN_MODELS
from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.outcome import COLLISION, SUCCESS
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards import REWARDS


class DawdlersConfig(ComponentConfig):
    """Humans that walk to their goals at a fraction of their preferred speed, ignoring everyone."""

    type: Literal["dawdlers"] = "dawdlers"
    pace: float = 0.5


@HUMAN_MODELS.register(DawdlersConfig)
class Dawdlers:
    def __init__(self, config: DawdlersConfig) -> None:
        self.pace = config.pace

    def velocities(self, state, time_step, running):  # (E, N, 2) m/s from the state before the step
        velocity = preferred_velocity(state.human_position, state.human_goal, state.human_v_pref * self.pace)
        return np.where(state.human_active[..., None], velocity, 0.0)


class ArrivalConfig(ComponentConfig):
    """+1 for reaching the goal, -1 for a collision, nothing else."""

    type: Literal["arrival"] = "arrival"


@REWARDS.register(ArrivalConfig)
class Arrival:
    def __init__(self, config: ArrivalConfig) -> None:
        pass

    def __call__(self, ctx, outcome):  # ctx: the step's geometry (crowdnav.sim.step_context.StepContext)
        arrived, hit = (outcome == SUCCESS).astype(float), (outcome == COLLISION).astype(float)
        return arrived - hit, {"arrived": arrived, "hit": hit}  # the terms appear in info as reward_*


def main(episodes: int) -> float:
    config = load_preset("crowdnav", {"human_model": {"type": "dawdlers", "pace": 0.3}, "reward": "arrival",
                                      "robot.visible": True})
    result = evaluate(config, make_policy("orca", config), split_seeds(config, "test", episodes), progress=False)
    success = result.summary["success_rate"].value
    print(f"ORCA among dawdlers, rewarded on arrival only: success {success:.2f}, "
          f"return {result.summary['discounted_return'].value:.3f}")
    return success


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=20)
    main(parser.parse_args().episodes)
