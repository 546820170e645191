"""Layering: what each layer's import pulls in, and what importing viz leaves alone."""

from __future__ import annotations

import subprocess
import sys
import textwrap


def run(code: str) -> str:
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


def test_the_simulator_imports_no_torch_or_matplotlib():
    # (gymnasium is imported by `import crowdnav` itself, to register the env ids; no module of
    # the simulator imports it: tests/test_import_graph.py)
    out = run("""
        import sys
        import crowdnav.sim, crowdnav.sim.simulator, crowdnav.sim.metrics, crowdnav.sim.record
        print(sorted(m for m in ("torch", "matplotlib") if m in sys.modules))
    """)
    assert out == "[]"


def test_viz_leaves_the_matplotlib_backend_alone(tmp_path):
    out = run(f"""
        import matplotlib
        matplotlib.use("svg")
        import numpy as np
        from crowdnav.envs.rollout import run_episodes
        from crowdnav.policies import make_policy
        from crowdnav.presets import load_preset
        from crowdnav.viz.trajectory import plot_trajectories
        config = load_preset("crowdnav")
        record = run_episodes(config, lambda: make_policy("orca", config), [100], progress=False)[0]
        plot_trajectories(record, {str(tmp_path / 'episode.png')!r})
        print(matplotlib.get_backend())
    """)
    assert out == "svg"
    assert (tmp_path / "episode.png").read_bytes()[:4] == b"\x89PNG"


def test_scripted_robots_never_load_torch():
    out = run("""
        import sys
        from crowdnav.cli.main import build_parser
        from crowdnav.envs.rollout import run_episodes
        from crowdnav.policies import make_policy
        from crowdnav.presets import load_preset
        build_parser()
        config = load_preset("crowdnav")
        run_episodes(config, lambda: make_policy("orca", config), [100], progress=False)
        print("torch" in sys.modules, "matplotlib" in sys.modules)
    """)
    assert out == "False False"
