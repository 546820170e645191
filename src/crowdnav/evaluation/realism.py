"""How real are the human models: their walk from 8 observed steps of real people against what
those people did next (the trajectory-prediction protocol of Social GAN and Trajectron++).

Every window of 20 annotated frames (0.4 s apart) of a recording is a sample: the people present
in all 20 are scored; everyone present in the last two observed frames walks in the simulation
(so that the scored people meet their neighbours), from where the 8th frame has them, at the
velocity of its last step. Predictors:

- `constant_velocity`: that velocity, kept;
- `linear`: the least-squares line through the 8 observed positions (Social GAN's Linear);
- any human model of the simulator (`orca`, `social_force`, ...): each person heads along their
  last velocity at its speed (their goal 100 m ahead on that line, so that no one slows down for a
  goal), stepped every `time_step` seconds with everyone else and no robot, radius `radius`;
- any lookahead predictor of the planners (`crowdnav.policies.transition`, e.g. `learned`): it
  moves everyone present one frame at a time from their state at the 8th frame, as a planner's
  lookahead steps once per decision, seeing the robot where the recording has one.

Recordings on another grid (a simulator's rollouts, `frame_step` seconds apart) are windowed the
same way: 8 observed and 12 predicted frames.

Metrics over the scored people: ADE (mean distance to the truth over the 12 predicted steps) and
FDE (at the 12th) in metres, and the share of them that come closer than `contact` (centre to
centre) to another scored person in the prediction while the two stayed farther apart in truth.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from crowdnav.envs.observation import HUMAN, ROBOT, ROBOT_FIELDS
from crowdnav.policies.transition import PREDICTORS, TransitionModel, make_transition
from crowdnav.sim.config import SimConfig
from crowdnav.sim.humans import HUMAN_MODELS
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.state import empty_state

OBSERVED, PREDICTED = 8, 12
FRAME_STEP = 0.4  # seconds between the recordings' frames
GOAL_AHEAD = 100.0  # metres: the simulated walkers' goals, far along their last heading
FORMULA_PREDICTORS = ("constant_velocity", "linear")


# The five standard test sets of the trajectory-prediction literature (Social GAN, Trajectron++):
# each held-out scene's whole recording, as split files named `<file>.txt`.
TEST_SETS = {"eth": ["biwi_eth"], "hotel": ["biwi_hotel"], "univ": ["students001", "students003"],
             "zara1": ["crowds_zara01"], "zara2": ["crowds_zara02"]}


@dataclass(frozen=True)
class Realism:
    """How close one predictor came to what real people did, over every window of a recording."""

    predictor: str
    ade: float  # metres
    fde: float  # metres
    false_contacts: float  # share of scored people in a contact that did not happen
    people: int  # scored person-windows
    windows: int = 0  # 20-frame windows with someone scored


def windows(position: np.ndarray, stride: int = 1) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """(first frame, scored people, walking people) of each 20-frame window with someone scored."""
    present = np.isfinite(position[..., 0])
    frames = OBSERVED + PREDICTED
    out = []
    for k0 in range(0, position.shape[0] - frames + 1, stride):
        scored = np.flatnonzero(present[k0:k0 + frames].all(axis=0))
        walking = np.flatnonzero(present[k0 + OBSERVED - 2:k0 + OBSERVED].all(axis=0))
        if scored.size:
            out.append((k0, scored, walking))
    return out


def formula_prediction(predictor: str, observed: np.ndarray) -> np.ndarray:
    """(P, 12, 2) from observed (P, 8, 2)."""
    t = np.arange(1, PREDICTED + 1)[None, :, None]
    if predictor == "constant_velocity":
        return observed[:, -1:] + (observed[:, -1:] - observed[:, -2:-1]) * t
    if predictor == "linear":
        times = np.arange(OBSERVED, dtype=float)
        design = np.stack([np.ones_like(times), times], axis=1)  # (8, 2)
        coef = np.linalg.lstsq(design, observed.transpose(1, 0, 2).reshape(OBSERVED, -1), rcond=None)[0]
        coef = coef.reshape(2, -1, 2)  # (intercept | slope, P, 2)
        future = OBSERVED - 1 + np.arange(1, PREDICTED + 1)
        return coef[0][:, None] + coef[1][:, None] * future[None, :, None]
    raise ValueError(f"unknown predictor {predictor!r}; choose one of {FORMULA_PREDICTORS} or a human model")


def substeps_of(frame_step: float, time_step: float) -> int:
    """How many steps of `time_step` seconds make one frame; refuses one that does not divide it."""
    substeps = round(frame_step / time_step)
    if substeps < 1 or abs(substeps * time_step - frame_step) > 1e-9:
        raise ValueError(f"time_step={time_step} s must divide the recording's {frame_step} s")
    return substeps


def simulated_prediction(model_name: str, position: np.ndarray, samples: list[tuple[int, np.ndarray, np.ndarray]],
                         time_step: float, radius: float, frame_step: float = FRAME_STEP) -> list[np.ndarray]:
    """Each sample's walkers (W, 12, 2) moved by the human model `model_name`, all samples at once."""
    substeps = substeps_of(frame_step, time_step)
    model = HUMAN_MODELS.build(HUMAN_MODELS.parse(model_name))
    n = max(len(w) for _, _, w in samples)
    state = empty_state(len(samples), n, 0)
    for e, (k0, _, walking) in enumerate(samples):
        last, before = position[k0 + OBSERVED - 1, walking], position[k0 + OBSERVED - 2, walking]
        velocity = (last - before) / frame_step
        speed = np.hypot(velocity[:, 0], velocity[:, 1])
        heading = velocity / np.maximum(speed, 1e-9)[:, None]
        m = len(walking)
        state.human_active[e, :m] = True
        state.human_position[e, :m] = last
        state.human_velocity[e, :m] = velocity
        state.human_goal[e, :m] = last + heading * GOAL_AHEAD * (speed > 1e-6)[:, None]
        state.human_v_pref[e, :m] = np.maximum(speed, 1e-3)
        state.human_radius[e, :m] = radius
    state.robot_position[:] = 1e6  # far away and invisible: the humans walk among themselves
    running = np.ones(len(samples), dtype=bool)
    frames = []
    for _ in range(PREDICTED):
        for _ in range(substeps):
            state.human_velocity[:] = model.velocities(state, time_step, running) * state.human_active[..., None]
            state.human_position += state.human_velocity * time_step
        frames.append(state.human_position.copy())
    walked = np.stack(frames, axis=2)  # (E, N, 12, 2)
    return [walked[e, :len(w)] for e, (_, _, w) in enumerate(samples)]


def transition_prediction(transition: TransitionModel, position: np.ndarray,
                          samples: list[tuple[int, np.ndarray, np.ndarray]], radius: float, frame_step: float,
                          group: np.ndarray | None = None, robot: np.ndarray | None = None) -> list[np.ndarray]:
    """Each sample's walkers (W, 12, 2) moved by a lookahead predictor one frame at a time, all
    samples at once; the robot (K, 2) where the recording has one (it keeps its last velocity),
    else far away."""
    n = max(len(w) for _, _, w in samples)
    e = len(samples)
    humans, mask = np.zeros((e, n, 5)), np.zeros((e, n), dtype=np.int8)
    groups = np.full((e, n), -1, dtype=np.int64)
    robots = np.zeros((e, len(ROBOT_FIELDS)))
    robots[:, ROBOT.position] = 1e6
    robots[:, ROBOT.radius], robots[:, ROBOT.v_pref] = 0.3, 1.0
    for row, (k0, _, walking) in enumerate(samples):
        last, before = position[k0 + OBSERVED - 1, walking], position[k0 + OBSERVED - 2, walking]
        m = len(walking)
        humans[row, :m, HUMAN.position], humans[row, :m, HUMAN.velocity] = last, (last - before) / frame_step
        humans[row, :m, HUMAN.radius], mask[row, :m] = radius, 1
        if group is not None:
            groups[row, :m] = group[walking]
        if robot is not None:
            robots[row, ROBOT.position] = robot[k0 + OBSERVED - 1]
            robots[row, ROBOT.velocity] = (robot[k0 + OBSERVED - 1] - robot[k0 + OBSERVED - 2]) / frame_step
    robots[:, ROBOT.goal] = robots[:, ROBOT.position]
    obs: dict[str, np.ndarray] = {"robot": robots, "humans": humans, "human_mask": mask, "human_group": groups}
    frames = []
    for _ in range(PREDICTED):
        obs["humans"] = transition.next_humans(obs, frame_step)
        obs["robot"][:, ROBOT.position] += obs["robot"][:, ROBOT.velocity] * frame_step
        frames.append(obs["humans"][..., HUMAN.position].copy())
    walked = np.stack(frames, axis=2)  # (E, N, 12, 2)
    return [walked[row, :len(w)] for row, (_, _, w) in enumerate(samples)]


@lru_cache(maxsize=8)  # (a learned predictor's file is read once for all the recordings of a run)
def predictor_for(name: str, model: str | None = None, robot_visible: bool = False) -> TransitionModel | None:
    """The lookahead predictor `name` names (None for a formula or a human model); refuses one
    that needs the simulator's future, which a recording does not have."""
    if name in FORMULA_PREDICTORS or name not in PREDICTORS.names():
        if model is not None:
            raise ValueError(f"a model file applies to a learned predictor, not to {name!r}")
        return None
    section = {"type": name, **({"model": model} if model is not None else {})}
    transition = make_transition(section, SimConfig(robot=RobotConfig(visible=robot_visible)))
    if transition.privileged:
        raise ValueError(f"predictor {name!r} reads the simulator's next step, which a recorded episode does not hold")
    return transition


def false_contact_people(predicted: np.ndarray, truth: np.ndarray, contact: float) -> int:
    """Scored people (P, 12, 2) in a predicted contact with another that the truth does not have."""
    def closest(tracks: np.ndarray) -> np.ndarray:
        d = np.hypot(*(tracks[:, None] - tracks[None]).transpose(3, 0, 1, 2)).min(axis=-1)  # (P, P)
        np.fill_diagonal(d, np.inf)
        return d

    false = (closest(predicted) < contact) & (closest(truth) >= contact)
    return int(false.any(axis=1).sum())


def check_predictor(predictor: str) -> None:
    """Refuse a name that is neither a formula predictor, a lookahead predictor nor a human model."""
    if predictor not in {*FORMULA_PREDICTORS, *PREDICTORS.names(), *HUMAN_MODELS.names()}:
        raise ValueError(f"unknown predictor {predictor!r}; choose one of {FORMULA_PREDICTORS}, a lookahead "
                         f"predictor {PREDICTORS.names()} or a human model {HUMAN_MODELS.names()}")


def realism(predictor: str, position: np.ndarray, time_step: float = 0.1, radius: float = 0.3,
            contact: float = 0.2, stride: int = 1, frame_step: float = FRAME_STEP, model: str | None = None,
            group: np.ndarray | None = None, robot: np.ndarray | None = None) -> Realism:
    """`predictor` (a formula's, a lookahead predictor's or a human model's name; `model`: a learned
    predictor's file) on every window of `position` (K, P, 2), a recording on its grid of
    `frame_step` seconds (`crowdnav.data.ethucy`: 0.4 s), NaN where a person is absent; `group`
    (P,) the people's groups and `robot` (K, 2) a robot's positions, where there are (the learned
    predictor reads them)."""
    check_predictor(predictor)
    transition = predictor_for(predictor, model, robot_visible=robot is not None)
    samples = windows(position, stride)
    if not samples:
        raise ValueError(f"the recording has no window of {OBSERVED + PREDICTED} frames with anyone in all of them")
    if transition is not None:
        walked = transition_prediction(transition, position, samples, radius, frame_step, group, robot)
    elif predictor not in FORMULA_PREDICTORS:
        walked = simulated_prediction(predictor, position, samples, time_step, radius, frame_step)
    errors, finals, false, people = [], [], 0, 0
    for e, (k0, scored, walking) in enumerate(samples):
        truth = position[k0 + OBSERVED:k0 + OBSERVED + PREDICTED, scored].transpose(1, 0, 2)  # (P, 12, 2)
        if predictor in FORMULA_PREDICTORS:
            guess = formula_prediction(predictor, position[k0:k0 + OBSERVED, scored].transpose(1, 0, 2))
        else:
            guess = walked[e][np.searchsorted(walking, scored)]
        distance = np.hypot(*(guess - truth).transpose(2, 0, 1))  # (P, 12)
        errors.append(distance.mean(axis=1))
        finals.append(distance[:, -1])
        false += false_contact_people(guess, truth, contact)
        people += len(scored)
    return Realism(predictor, float(np.concatenate(errors).mean()), float(np.concatenate(finals).mean()),
                   false / people, people, len(samples))


def pooled(predictor: str, parts: list[Realism]) -> Realism:
    """Several recordings' results as one, weighted by their scored people."""
    people = sum(r.people for r in parts)

    def mean(field: str) -> float:
        return sum(getattr(r, field) * r.people for r in parts) / people

    return Realism(predictor, mean("ade"), mean("fde"), mean("false_contacts"), people, sum(r.windows for r in parts))


def test_sets(predictor: str, data: str | Path, model: str | None = None) -> dict[str, Realism]:
    """`realism` of `predictor` on each of TEST_SETS, read from the split files in `data` (UNIV's
    two recordings pooled, weighted by their scored people)."""
    from crowdnav.data.ethucy import read_split_file

    check_predictor(predictor)
    predictor_for(predictor, model)  # (a bad name or model file fails before any file is read)
    return {scene: pooled(predictor, [realism(predictor, read_split_file(Path(data) / f"{name}.txt")[0], model=model)
                                      for name in files])
            for scene, files in TEST_SETS.items()}


ROLLOUT_ROBOT = "orca"  # who drives the robot in the simulator rollouts a predictor is scored on


def rollout_realism(predictor: str, setting: SimConfig, seeds: list[int], model: str | None = None,
                    progress: bool = False) -> Realism:
    """`realism` of `predictor` on the humans of simulator episodes (one per seed, the robot
    driven by ORCA), windowed on the setting's own step: 8 observed and 12 predicted steps, the
    predictor stepping once per step, seeing the walking groups and the robot as the humans do."""
    from crowdnav.envs.rollout import run_episodes
    from crowdnav.policies import make_policy

    check_predictor(predictor)
    predictor_for(predictor, model)
    robot = make_policy(ROLLOUT_ROBOT, setting)
    records = run_episodes(setting, lambda: robot, seeds, progress=progress)
    parts = []
    for record in records:
        position = record.human_position.copy()
        if record.human_present is not None:
            position[~record.human_present] = np.nan
        if position.shape[0] < OBSERVED + PREDICTED:
            continue  # (an episode shorter than one window)
        parts.append(realism(predictor, position, time_step=setting.time_step, frame_step=setting.time_step,
                             radius=float(np.mean(record.human_radius)), model=model, group=record.human_group,
                             robot=record.robot_position if setting.robot.visible else None))
    if not parts:
        raise ValueError(f"no episode lasted the {OBSERVED + PREDICTED} steps of one window")
    return pooled(predictor, parts)
