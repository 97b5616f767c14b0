"""Cost of the 3D vehicle model against the planar one, on two scenarios, printed as the
figures docs/vehicle-3d.md quotes:

- the LFDM Sedan (parameters mapped by benchmarks/lfdm_compare.py from
  ../shared/peers/lfdm, TMeasy tires) on a 30 s sine steer at 20 m/s, 2 ms steps;
- the Quick-start 60 degree example (examples/ricsac-style-60deg.yaml) from its impact to rest,
  with "model": "3d" on both cars.

Each spec is run by the core's `examples/run_spec.rs` (median wall time of RUNS runs, the model
built once) and, with --instructions, counted by cachegrind (3 runs).

    python benchmarks/vehicle3d_cost.py [--runs 50] [--instructions]
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))


def sedan_specs() -> dict[str, dict]:
    import lfdm_compare as lc

    folder = REPO.parent / "shared" / "peers" / "lfdm" / "wheeled_vehicle_models" / "24dof" / "data" / "json" / "Sedan"
    p = lc.lfdm_params(folder)
    out = {}
    for model in ("3d", "planar"):
        v = lc.crashrecon_vehicle(p, model)
        v["initial"] = {"x": 0.0, "y": 0.0, "heading": 0.0, "speed": 20.0}
        t = [0.1 * k for k in range(301)]
        v["inputs"] = {"steer": {"at": t, "value": [0.05 * math.sin(0.5 * x) for x in t]},
                       "follow_speed": {"target": {"at": [0.0], "value": [20.0]}, "time_constant": 0.5}}
        out[f"sedan_{model}"] = {"vehicles": [v], "road": {"mu": 1.0}, "contact": {"enabled": False},
                                 "options": {"t_max": 30.0, "record": False}}
    return out


def sixty_specs() -> dict[str, dict]:
    from crashrecon.case import load_case
    from crashrecon.compile import compile_case

    planar = compile_case(load_case(REPO / "examples" / "ricsac-style-60deg.yaml"))
    planar["options"]["record"] = False
    three = copy.deepcopy(planar)
    for v in three["vehicles"]:
        v["model"] = "3d"
    return {"sixty_3d": three, "sixty_planar": planar}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--instructions", action="store_true", help="also count instructions with cachegrind")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "crashrecon-core", "--example", "run_spec"],
                   cwd=REPO, check=True)
    exe = REPO / "target" / "release" / "examples" / "run_spec"
    specs = {**sedan_specs(), **sixty_specs()}
    with tempfile.TemporaryDirectory() as tmp:
        for name, spec in specs.items():
            path = Path(tmp) / f"{name}.json"
            path.write_text(json.dumps(spec))
            line = subprocess.run([str(exe), str(path), str(args.runs)], capture_output=True, text=True, check=True).stdout.strip()
            text = f"{name:14s} {line}"
            if args.instructions and shutil.which("valgrind"):
                cg = subprocess.run(["valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null",
                                     str(exe), str(path), "3"], capture_output=True, text=True)
                refs = re.search(r"I\s+refs:\s+([\d,]+)", cg.stderr)
                text += f"; instructions of 3 runs {refs.group(1) if refs else '?'}"
            print(text, flush=True)


if __name__ == "__main__":
    main()
