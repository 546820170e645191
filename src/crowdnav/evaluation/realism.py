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
  goal), stepped every `time_step` seconds with everyone else and no robot, radius `radius`.

Metrics over the scored people: ADE (mean distance to the truth over the 12 predicted steps) and
FDE (at the 12th) in metres, and the share of them that come closer than `contact` (centre to
centre) to another scored person in the prediction while the two stayed farther apart in truth.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crowdnav.sim.humans import HUMAN_MODELS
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


def simulated_prediction(model_name: str, position: np.ndarray, samples: list[tuple[int, np.ndarray, np.ndarray]],
                         time_step: float, radius: float) -> list[np.ndarray]:
    """Each sample's walkers (W, 12, 2) moved by the human model `model_name`, all samples at once."""
    substeps = round(FRAME_STEP / time_step)
    if substeps < 1 or abs(substeps * time_step - FRAME_STEP) > 1e-9:
        raise ValueError(f"time_step={time_step} s must divide the recording's {FRAME_STEP} s")
    model = HUMAN_MODELS.build(HUMAN_MODELS.parse(model_name))
    n = max(len(w) for _, _, w in samples)
    state = empty_state(len(samples), n, 0)
    for e, (k0, _, walking) in enumerate(samples):
        last, before = position[k0 + OBSERVED - 1, walking], position[k0 + OBSERVED - 2, walking]
        velocity = (last - before) / FRAME_STEP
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


def false_contact_people(predicted: np.ndarray, truth: np.ndarray, contact: float) -> int:
    """Scored people (P, 12, 2) in a predicted contact with another that the truth does not have."""
    def closest(tracks: np.ndarray) -> np.ndarray:
        d = np.hypot(*(tracks[:, None] - tracks[None]).transpose(3, 0, 1, 2)).min(axis=-1)  # (P, P)
        np.fill_diagonal(d, np.inf)
        return d

    false = (closest(predicted) < contact) & (closest(truth) >= contact)
    return int(false.any(axis=1).sum())


def check_predictor(predictor: str) -> None:
    """Refuse a name that is neither a formula predictor nor a registered human model."""
    if predictor not in FORMULA_PREDICTORS and predictor not in HUMAN_MODELS.names():
        raise ValueError(f"unknown predictor {predictor!r}; choose one of {FORMULA_PREDICTORS} or a human model "
                         f"{HUMAN_MODELS.names()}")


def realism(predictor: str, position: np.ndarray, time_step: float = 0.1, radius: float = 0.3,
            contact: float = 0.2, stride: int = 1) -> Realism:
    """`predictor` (a formula or a human model's name) on every window of `position` (K, P, 2), a
    recording on its 0.4 s grid (`crowdnav.data.ethucy`), NaN where a person is absent."""
    check_predictor(predictor)
    samples = windows(position, stride)
    if not samples:
        raise ValueError(f"the recording has no window of {OBSERVED + PREDICTED} frames with anyone in all of them")
    if predictor not in FORMULA_PREDICTORS:
        walked = simulated_prediction(predictor, position, samples, time_step, radius)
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


def test_sets(predictor: str, data: str | Path) -> dict[str, Realism]:
    """`realism` of `predictor` on each of TEST_SETS, read from the split files in `data` (UNIV's
    two recordings pooled, weighted by their scored people)."""
    from crowdnav.data.ethucy import read_split_file

    check_predictor(predictor)
    out = {}
    for scene, files in TEST_SETS.items():
        parts = [realism(predictor, read_split_file(Path(data) / f"{name}.txt")[0]) for name in files]
        people = sum(r.people for r in parts)

        def pooled(field: str) -> float:
            return sum(getattr(r, field) * r.people for r in parts) / people

        out[scene] = Realism(predictor, pooled("ade"), pooled("fde"), pooled("false_contacts"), people,
                             sum(r.windows for r in parts))
    return out
