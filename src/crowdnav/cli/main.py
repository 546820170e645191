"""The `crowdnav` command: evaluate policies, replay scenario files, render episodes."""

from __future__ import annotations

import argparse
import logging
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

EXIT_USAGE = 2


def _fail(message: str) -> int:
    print(f"crowdnav: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def check_policy_options(args: argparse.Namespace) -> None:
    """Refuse options that mean nothing for the chosen policy instead of silently ignoring them."""
    from crowdnav.policies import LEARNED_POLICIES, SCRIPTED_POLICIES

    if args.safety_space < 0:
        raise ValueError(f"--safety-space must be non-negative metres, got {args.safety_space}")
    if args.safety_space and args.policy != "orca":
        raise ValueError(f"--safety-space applies to the orca policy only, not {args.policy}")
    if args.model is not None and args.policy in SCRIPTED_POLICIES:
        raise ValueError(f"--model applies to learned policies only; {args.policy} is scripted")
    if args.lookahead is not None and args.policy not in LEARNED_POLICIES:
        raise ValueError(f"--lookahead applies to the value-network planners ({', '.join(LEARNED_POLICIES)}) only")
    if getattr(args, "predictor_model", None) is not None and args.lookahead != "learned":
        raise ValueError("--predictor-model applies to --lookahead learned only")
    if args.threads is not None:
        if args.threads < 1:
            raise ValueError(f"--threads must be at least 1, got {args.threads}")
        if args.threads > (os.cpu_count() or 1):
            raise ValueError(f"--threads {args.threads} exceeds this machine's {os.cpu_count()} CPUs (each thread "
                             "beyond them only waits)")
        if args.policy in SCRIPTED_POLICIES:
            raise ValueError(f"--threads applies to learned policies only; {args.policy} is scripted and uses no torch")


def set_torch_threads(args: argparse.Namespace) -> None:
    """One intra-op torch thread unless asked: on a busy host more threads than free cores make
    every decision wait (BENCHMARKS.md: `evaluate --policy sarl` 3.9x slower with 2 threads beside
    one busy process on 2 cores, unchanged with 1)."""
    from crowdnav.policies import SCRIPTED_POLICIES

    if args.policy not in SCRIPTED_POLICIES:
        import torch

        torch.set_num_threads(args.threads or 1)


def crowd_of(scenario: object) -> str:
    """Who a scenario's episodes hold: a number of humans, or a recorded scene's name."""
    humans = getattr(scenario, "num_humans", None)
    return f"{humans:>3} humans" if humans is not None else f"scene {getattr(scenario, 'scene', '?')}"


def cmd_evaluate(args: argparse.Namespace) -> int:
    """`crowdnav evaluate`: a policy over a split's seeded cases; the metrics table, and the run's files with --out."""
    from crowdnav.evaluation.artifacts import check_output_dir
    from crowdnav.evaluation.evaluate import evaluate, split_seeds, write_evaluation
    from crowdnav.evaluation.summary import format_table
    from crowdnav.policies import SCRIPTED_POLICIES, make_policy
    from crowdnav.presets import load_preset, parse_override

    try:
        check_policy_options(args)
        if args.out:
            check_output_dir(args.out, "summary.json", args.overwrite)
        overrides = dict(parse_override(text) for text in args.set)
        if args.visible is not None:
            overrides["robot.visible"] = args.visible
        if args.humans is not None:
            overrides["scenario.num_humans"] = args.humans
        if args.scenario is not None:
            overrides["scenario.type"] = args.scenario
        config = load_preset(args.preset, overrides)
        seeds = split_seeds(config, args.split, args.episodes)
        set_torch_threads(args)
        lookahead = args.lookahead
        if args.predictor_model is not None:
            lookahead = {"type": "learned", "model": args.predictor_model}
        policy = make_policy(args.policy, config, args.safety_space, args.model, lookahead)  # fails fast
        announce_first_run()
        result = evaluate(config, policy, seeds, batch_size=args.batch_size, progress=not args.quiet)
    except ValueError as err:  # also a crowd that does not fit its scenario
        return _fail(str(err))
    visibility = "visible" if config.robot.visible else "invisible"
    title = (f"{args.policy} on {args.preset} ({config.scenario.type}, {crowd_of(config.scenario)}, "
             f"{visibility} robot), {args.split} split")
    print(format_table(result.summary, title))
    if args.out:
        out = Path(args.out)
        write_evaluation(out, result, config, {
            "policy": args.policy, "preset": args.preset, "split": args.split, "episodes": len(seeds),
            "safety_space": args.safety_space, "model": args.model,
            "model_sha256": getattr(policy, "model_sha256", None),
            "lookahead": getattr(getattr(policy, "transition", None), "name", None),
            "lookahead_model": args.predictor_model,
            "lookahead_sha256": getattr(getattr(policy, "transition", None), "model_sha256", None),
            "torch_threads": None if args.policy in SCRIPTED_POLICIES else args.threads or 1})
        print(f"wrote {out / 'summary.json'}, {out / 'episodes.csv'} and {len(seeds)} records in {out / 'episodes'}")
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    """`crowdnav train`: a value network, a PPO robot or the lookahead predictor, into --out."""
    from crowdnav.presets import parse_override
    from crowdnav.training.run import train_policy

    try:
        overrides = dict(parse_override(text) for text in args.set)
        announce_first_run()
        model = train_policy(args.policy, args.preset, overrides, args.out, resume=args.resume,
                             progress=not args.quiet, tensorboard=args.tensorboard, device=args.device)
    except ValueError as err:
        return _fail(str(err))
    kept = " and the checkpoint" if any(Path(args.out).glob("checkpoint*")) else ""
    print(f"wrote {model} (best on validation), {Path(args.out) / 'metrics.csv'}{kept}")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    """`crowdnav sweep`: every cell of a sweep spec, on local processes or a Ray cluster."""
    from crowdnav.sweeps import SweepSpecError, load_spec, run_sweep

    if args.workers < 1:
        return _fail(f"--workers must be at least 1, got {args.workers}")
    try:
        spec = load_spec(args.spec)
        announce_first_run()
        results = run_sweep(spec, args.out, workers=args.workers, ray_address=args.ray, progress=not args.quiet)
    except (SweepSpecError, ValueError) as err:  # (ValueError: a Ray cluster that cannot be reached)
        return _fail(str(err))
    print(f"wrote {results}, {results.parent / 'summary.md'} and {results.parent / 'success_rate.png'}")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """`crowdnav simulate`: play a scene file with a policy and record the episode."""
    from crowdnav.evaluation.replay import replay
    from crowdnav.sim.npz import write_npz_atomic
    from crowdnav.sim.scene_file import ScenarioFileError, load_scenario_file

    if args.steps < 0:
        return _fail(f"--steps must be non-negative, got {args.steps}")
    try:
        spec = load_scenario_file(args.file)
    except ScenarioFileError as err:
        return _fail(str(err))
    out = Path(args.out)
    if out.is_dir():
        return _fail(f"--out {out} is a directory; give the .npz file to write")
    announce_first_run()
    result = replay(spec, args.steps)
    arrays = {"positions": result.positions, "velocities": result.velocities}
    if result.outcome is not None:
        arrays["outcome"] = np.array(result.outcome)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_npz_atomic(out, arrays)
    steps = result.positions.shape[0] - 1
    ending = f", outcome {result.outcome}" if result.outcome is not None else ""
    print(f"wrote {out}: {steps} steps of {result.positions.shape[1]} agents{ending}")
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    """`crowdnav render`: pictures or an animation of a recorded episode."""
    from crowdnav.sim.record import load_record
    from crowdnav.viz.animation import animate
    from crowdnav.viz.trajectory import plot_trajectories

    source = Path(args.record)
    if source.is_dir():
        source = source / "episodes" / f"episode_{args.episode}.npz" if args.episode is not None else source
        if source.is_dir():
            return _fail(f"{args.record} is a directory: pass --episode SEED to pick a record from it")
    try:
        record = load_record(source)
    except (ValueError, FileNotFoundError) as err:
        return _fail(str(err))
    notes: dict[str, Any] = {"attention": record.attention} if record.attention is not None else {}  # recorded by evaluate
    if args.policy is not None:
        from crowdnav.evaluation.annotate import annotate
        from crowdnav.policies import load_planner
        from crowdnav.presets import load_preset

        try:
            planner = load_planner(args.policy, load_preset(args.preset), args.model)
        except ValueError as err:
            return _fail(str(err))
        a = annotate(record, planner)
        notes = {"attention": a.attention, "action_scores": a.action_scores, "actions": a.actions}
    out = Path(args.out) if args.out else source.with_suffix("")
    if out.is_dir():
        return _fail(f"--out {out} is a directory; give a path without suffix, e.g. {out / 'episode'}")
    if not os.access(out.parent if out.parent.exists() else Path.cwd(), os.W_OK):
        return _fail(f"cannot write pictures to {out.parent}: permission denied")
    written = []
    if args.format in ("png", "all"):
        written.append(plot_trajectories(record, out.with_suffix(".png")))
    if args.format in ("mp4", "all"):
        written.append(animate(record, out.with_suffix(".mp4"), **notes))
    if args.format == "gif":
        written.append(animate(record, out.with_suffix(".gif"), **notes))
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    """`crowdnav view`: the HTML replay viewer of an evaluation run."""
    from crowdnav.evaluation.runs import load_evaluation
    from crowdnav.viz.viewer import write_viewer

    out = Path(args.out) if args.out else Path(args.run) / "viewer.html"
    if out.is_dir():
        return _fail(f"--out {out} is a directory; give a file name, e.g. {out / 'viewer.html'}")
    if out.suffix.lower() not in (".html", ".htm"):  # (never over a run's own data: episodes.csv, records)
        return _fail(f"--out {out} is not an .html file; give the viewer's file name, e.g. {out.with_suffix('.html')}")
    try:
        run = load_evaluation(args.run)
        path = write_viewer(run, out)
    except ValueError as err:
        return _fail(str(err))
    print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB, {len(run.episodes)} episodes): open it in a browser")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    """`crowdnav report`: one HTML and Markdown report of evaluation and training runs."""
    from crowdnav.evaluation.artifacts import check_output_dir
    from crowdnav.viz.report import write_report

    try:
        check_output_dir(args.out, "report.html", args.overwrite)
        html_path, md_path = write_report(args.runs, args.out)
    except ValueError as err:
        return _fail(str(err))
    print(f"wrote {html_path} and {md_path}")
    return 0


def cmd_predict(args: argparse.Namespace) -> int:
    """`crowdnav predict`: ADE/FDE of a predictor on the five ETH/UCY test sets, or on the humans of
    a preset's test episodes."""
    from dataclasses import asdict

    from crowdnav.atomic_files import write_json_atomic
    from crowdnav.evaluation.evaluate import split_seeds
    from crowdnav.evaluation.realism import FRAME_STEP, OBSERVED, PREDICTED, rollout_realism, test_sets
    from crowdnav.presets import load_preset, parse_override

    if (args.data is None) == (args.preset is None):
        return _fail("give --data DIR (the ETH/UCY split files) or --preset NAME (simulator episodes), one of them")
    try:
        if args.data is not None:
            results, step = test_sets(args.predictor, args.data, args.predictor_model), FRAME_STEP
        else:
            setting = load_preset(args.preset, dict(parse_override(text) for text in args.set))
            seeds = split_seeds(setting, "test", args.episodes)
            results = {args.preset: rollout_realism(args.predictor, setting, seeds, args.predictor_model,
                                                    progress=True)}
            step = setting.time_step
    except ValueError as err:  # also a malformed or missing split file, a bad preset or model file
        return _fail(str(err))
    scenes = {scene: {k: v for k, v in asdict(r).items() if k != "predictor"} for scene, r in results.items()}
    report = {"predictor": args.predictor, "predictor_model": args.predictor_model, "observed_steps": OBSERVED,
              "predicted_steps": PREDICTED, "step_seconds": step, "scenes": scenes,
              "mean": {k: sum(s[k] for s in scenes.values()) / len(scenes) for k in ("ade", "fde")}}
    if args.preset is not None:
        report |= {"preset": args.preset, "episodes": args.episodes, "robot": "orca"}
    for scene, s in scenes.items():
        print(f"{scene:<6} ADE {s['ade']:.3f} m  FDE {s['fde']:.3f} m  ({s['windows']} windows, {s['people']} people)")
    if len(scenes) > 1:
        print(f"mean   ADE {report['mean']['ade']:.3f} m  FDE {report['mean']['fde']:.3f} m")
    if args.out:
        write_json_atomic(args.out, report)
        print(f"wrote {args.out}")
    return 0


def cmd_presets(args: argparse.Namespace) -> int:
    """`crowdnav presets`: one line per shipped setting."""
    from crowdnav.presets import load_preset, preset_names

    for name in preset_names():
        c = load_preset(name)
        print(f"{name:<20}{c.scenario.type:<18}{crowd_of(c.scenario):<12}{c.human_model.type:<13}"
              f"robot {'visible' if c.robot.visible else 'invisible'}")
    return 0


def cmd_components(args: argparse.Namespace) -> int:
    """`crowdnav components`: every registered component by kind, its fields and defaults, and the plugins loaded."""
    import crowdnav.envs.observation  # noqa: F401  (each import registers its kind's built-ins)
    import crowdnav.policies  # noqa: F401
    import crowdnav.sim.config  # noqa: F401
    from crowdnav.plugins import loaded_plugins
    from crowdnav.sim.registry import REGISTRIES

    for kind, registry in sorted(REGISTRIES.items()):
        print(kind)
        for name in registry.names():
            model = registry.config_model(name)
            fields = " ".join(f"{field}={info.default!r}" for field, info in model.model_fields.items() if field != "type")
            doc = (model.__doc__ or "").strip().splitlines()
            print(f"  {name}" + (f": {doc[0]}" if doc else ""))
            if fields:
                print(f"      {fields}")
        print()
    plugins = loaded_plugins()
    print("plugins: " + (", ".join(plugins) if plugins else "none"))
    return 0


def cmd_warmup(args: argparse.Namespace) -> int:
    """`crowdnav warmup`: compile every kernel the shipped presets need, once."""
    from crowdnav.evaluation.warmup import warm_up

    tasks = warm_up(progress=not args.quiet)
    print(f"compiled the kernels of {tasks} preset and policy pairs; later runs load them from numba's cache")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The `crowdnav` argument parser."""
    return build_parsers()[0]


def build_parsers() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    """The `crowdnav` parser and each subcommand's (for the documentation's command reference)."""
    from crowdnav import __version__
    from crowdnav.policies import LEARNED_POLICIES, POLICIES, PPO_NAMES
    from crowdnav.policies.transition import PREDICTORS
    from crowdnav.sim.scenarios import SCENARIOS
    from crowdnav.sim.splits import SPLITS

    parser = argparse.ArgumentParser(prog="crowdnav", description=__doc__)
    parser.add_argument("--version", action="version", version=f"crowdnav {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log at INFO level")
    sub = parser.add_subparsers(dest="command", required=True)
    commands: dict[str, argparse.ArgumentParser] = {}

    def command(name: str, **kwargs: Any) -> argparse.ArgumentParser:
        commands[name] = sub.add_parser(name, **kwargs)
        return commands[name]

    ev = command("evaluate", help="run a policy over a seeded split and print the metrics table")
    ev.add_argument("--policy", default="orca", choices=POLICIES.names())
    ev.add_argument("--preset", default="crowdnav", help="see `crowdnav presets`")
    ev.add_argument("--split", default="test", choices=SPLITS)
    ev.add_argument("--episodes", type=int, default=None, help="first N cases of the split (default: all)")
    vis = ev.add_mutually_exclusive_group()
    vis.add_argument("--visible", dest="visible", action="store_true", default=None, help="humans see the robot")
    vis.add_argument("--invisible", dest="visible", action="store_false", help="humans ignore the robot")
    ev.add_argument("--humans", type=int, default=None, help="number of humans")
    ev.add_argument("--scenario", default=None, choices=SCENARIOS.names())
    ev.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override any config field, e.g. --set scenario.circle_radius=5 or --set human_model=linear")
    ev.add_argument("--safety-space", type=float, default=0.0, help="ORCA robot's extra radius (m)")
    ev.add_argument("--model", default=None, help="learned policies: model file or training directory "
                    "(default: the model shipped with crowdnav)")
    ev.add_argument("--lookahead", default=None, choices=PREDICTORS.names(),
                    help="learned policies: how the planner predicts the humans (default: as the model was trained); "
                         "learned: the network shipped with crowdnav (train one with `crowdnav train --policy predictor`)")
    ev.add_argument("--predictor-model", default=None, metavar="PATH",
                    help="with --lookahead learned: a predictor.pt or its training directory (default: the shipped one)")
    ev.add_argument("--batch-size", type=int, default=100, help="envs stepped together")
    ev.add_argument("--threads", type=int, default=None,
                    help="torch threads for learned policies (default 1: fastest for these small networks, "
                         "and steady on a busy host)")
    ev.add_argument("--out", default=None, help="directory for summary.json, episodes.csv and records")
    ev.add_argument("--overwrite", action="store_true", help="replace an earlier evaluation in --out")
    ev.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    ev.set_defaults(func=cmd_evaluate)

    tr = command("train", help="train a value network (imitation of ORCA, then TD learning) or a PPO robot")
    tr.add_argument("--policy", required=True, choices=[*LEARNED_POLICIES, *PPO_NAMES, "predictor"],
                    help="a robot to train, or predictor: the lookahead's learned predictor of the humans")
    tr.add_argument("--preset", default=None, help="training recipe: paper (default), fresh, fast, group, smoke for "
                    "value networks; default, curriculum, density, density_finetune, density_imitation, smoke for "
                    "PPO; default, smoke for the predictor")
    tr.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a training field, e.g. --set rl_episodes=2000 or --set env_preset=square_crossing")
    tr.add_argument("--out", required=True, help="run directory (model.pt, checkpoint.pt, metrics.csv)")
    tr.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint (a larger --set rl_episodes=N trains it longer)")
    tr.add_argument("--device", default="auto", choices=("auto", "cpu", "cuda"),
                    help="where PPO's updates run: auto takes a GPU when torch sees one (value networks: the CPU)")
    tr.add_argument("--tensorboard", action="store_true",
                    help="also log to --out/tensorboard (needs: pip install 'crowdnav[tensorboard]')")
    tr.add_argument("-q", "--quiet", action="store_true", help="no progress bars")
    tr.set_defaults(func=cmd_train)

    sw = command("sweep", help="run a grid of train/evaluate cells (local processes or a Ray cluster)")
    sw.add_argument("spec", help="sweep spec (YAML); see crowdnav.sweeps.spec")
    sw.add_argument("--out", required=True, help="sweep directory; rerunning skips finished cells")
    sw.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local worker processes (default: cores)")
    sw.add_argument("--ray", default=None, metavar="ADDRESS", help="run cells as Ray tasks: 'auto' or HOST:PORT")
    sw.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)

    sim = command("simulate", help="replay one episode described in a YAML or JSON scenario file")
    sim.add_argument("file")
    sim.add_argument("--steps", type=int, required=True)
    sim.add_argument("--out", required=True, help="output .npz with positions, velocities (and outcome)")
    sim.set_defaults(func=cmd_simulate)

    ren = command("render", help="draw an episode record as PNG and MP4 (GIF without ffmpeg)")
    ren.add_argument("record", help="an episode .npz, or an evaluate --out directory with --episode")
    ren.add_argument("--episode", type=int, default=None, help="seed of the episode in an --out directory")
    ren.add_argument("--format", default="all", choices=("png", "mp4", "gif", "all"))
    ren.add_argument("--out", default=None, help="output path without suffix (default: beside the record)")
    ren.add_argument("--policy", default=None, choices=LEARNED_POLICIES,
                     help="annotate the animation with this planner's attention and action values")
    ren.add_argument("--model", default=None, help="model for --policy (default: the shipped one)")
    ren.add_argument("--preset", default="crowdnav", help="setting the planner assumes (time step, reward)")
    ren.set_defaults(func=cmd_render)

    view = command("view", help="write a self-contained HTML replay of every episode of an evaluation run")
    view.add_argument("run", help="an evaluate --out directory")
    view.add_argument("--out", default=None, help="HTML file to write (default: RUN/viewer.html)")
    view.set_defaults(func=cmd_view)

    rep = command("report", help="compare runs in an HTML and Markdown report with figures and viewers")
    rep.add_argument("runs", nargs="+", help="evaluate --out and/or train --out directories")
    rep.add_argument("--out", required=True, help="directory for report.html, report.md, figures/, viewers/")
    rep.add_argument("--overwrite", action="store_true", help="replace a report already in --out")
    rep.set_defaults(func=cmd_report)

    pred = command("predict", help="how well a predictor (or a human model) foresees people: ADE/FDE on the five "
                   "ETH/UCY test sets, or on the humans of a preset's test episodes")
    pred.add_argument("--predictor", default="constant_velocity",
                      help="constant_velocity, linear, a lookahead predictor (learned) or a human model's name "
                           "(orca, social_force, ...)")
    pred.add_argument("--predictor-model", default=None, metavar="PATH",
                      help="with --predictor learned: a predictor.pt or its training directory (default: the shipped one)")
    pred.add_argument("--data", default=None, help="folder of the trajectory-prediction split files (biwi_eth.txt, ...)")
    pred.add_argument("--preset", default=None,
                      help="instead of --data: the humans of this preset's test episodes (the robot driven by ORCA), "
                           "8 observed and 12 predicted steps of the preset's time step")
    pred.add_argument("--episodes", type=int, default=100, help="with --preset: test episodes (default 100)")
    pred.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="with --preset: override a field")
    pred.add_argument("--out", default=None, help="write the figures as JSON here")
    pred.set_defaults(func=cmd_predict)

    pre = command("presets", help="list the shipped presets")
    pre.set_defaults(func=cmd_presets)

    comp = command("components", help="list every registered component by kind, with its config fields "
                          "and defaults (plugins included)")
    comp.set_defaults(func=cmd_components)

    warm = command("warmup", help="compile every numba kernel once for this machine (for install scripts)")
    warm.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    warm.set_defaults(func=cmd_warmup)
    return parser, commands


FIRST_RUN_NOTE = ("crowdnav: compiling its numba kernels for this machine, once (about 10-30 s; "
                  "later runs load them from numba's cache; `crowdnav warmup` compiles them all ahead)")


_first_run: bool | None = None  # this command compiles the kernels (None: not known yet)


def announce_first_run() -> None:
    """Before a command's simulation starts: say so if this machine has not compiled the kernels yet."""
    global _first_run
    from crowdnav.evaluation.warmup import kernels_compiled

    _first_run = not kernels_compiled()
    if _first_run:
        print(FIRST_RUN_NOTE, file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    """Run the command `argv` (default: the process's arguments); returns its exit status."""
    global _first_run
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(message)s")
    _first_run = None
    try:
        status = args.func(args)
    except OSError as err:  # an unwritable or vanished path met while working: a message, not a traceback
        return _fail(f"{err.filename or 'file'}: {err.strerror}" if err.strerror else str(err))
    if _first_run and status == 0:
        from crowdnav.evaluation.warmup import mark_compiled

        mark_compiled()
    return status


def run() -> None:
    """The `crowdnav` console script."""
    sys.exit(main())


if __name__ == "__main__":
    run()
