import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest

# torch's CPU kernels (MKL's, ATen's and oneDNN's vector code) are chosen by the CPU and differ in
# the last bits, enough to flip a near-tie of a learned planner (one step of one of 500 test
# episodes); pinned to their AVX2 versions, every CPU with AVX2 runs the same code and so should
# give the golden test's numbers: the pins its reference was written under
# (tests/golden/write_learned.py). Set before anything loads torch.
for name, value in json.loads((Path(__file__).parent / "golden" / "learned.json").read_text())["numerics"].items():
    os.environ.setdefault(name, value)

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(scope="session")
def toy_plugin_path(tmp_path_factory) -> Path:
    """A tiny plugin package (tests/toy_plugin.py) on a folder to put on PYTHONPATH."""
    from toy_plugin import install_toy_plugin

    return install_toy_plugin(tmp_path_factory.mktemp("site"))


@pytest.fixture(scope="session")
def ray_cluster(tmp_path_factory, toy_plugin_path):
    """A real Ray head on 127.0.0.1, started here and stopped afterwards; its workers start with the
    toy plugin on their path. One per test process: `ray stop` stops every cluster on the
    machine, so the tests that use it share one xdist group."""
    from toy_plugin import with_plugin_path

    ray_bin = shutil.which("ray", path=os.path.dirname(sys.executable))
    assert ray_bin, "the ray extra is installed by the README's test command"
    token = tmp_path_factory.mktemp("ray") / "token"
    token.write_text(secrets.token_hex(32))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = with_plugin_path({**os.environ, "RAY_AUTH_TOKEN_PATH": str(token)}, toy_plugin_path)
    subprocess.run([ray_bin, "start", "--head", "--node-ip-address=127.0.0.1", f"--port={port}", "--num-cpus=2",
                    "--include-dashboard=false", "--disable-usage-stats"], env=env, check=True, capture_output=True)
    previous = os.environ.get("RAY_AUTH_TOKEN_PATH")
    os.environ["RAY_AUTH_TOKEN_PATH"] = str(token)
    try:
        yield f"127.0.0.1:{port}"
    finally:
        subprocess.run([ray_bin, "stop", "--force"], env=env, capture_output=True)
        if previous is None:
            os.environ.pop("RAY_AUTH_TOKEN_PATH", None)
        else:
            os.environ["RAY_AUTH_TOKEN_PATH"] = previous
