import json
import os
import sys
from pathlib import Path

# torch's CPU kernels (MKL's, ATen's and oneDNN's vector code) are chosen by the CPU and differ in
# the last bits, enough to flip a near-tie of a learned planner (one step of one of 500 test
# episodes); pinned to their AVX2 versions, every CPU with AVX2 runs the same code and so should
# give the golden test's numbers: the pins its reference was written under
# (tests/golden/write_learned.py). Set before anything loads torch.
for name, value in json.loads((Path(__file__).parent / "golden" / "learned.json").read_text())["numerics"].items():
    os.environ.setdefault(name, value)

sys.path.insert(0, str(Path(__file__).parent))
