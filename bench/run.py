#!/usr/bin/env python3
"""`make bench`: runs every bench/bench_*.py (or those named) and prints each figure beside its target.

Exits non-zero when any script does: a figure that missed its target (bench/_report.py) or a crash.
"""
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(names, here: Path = HERE) -> int:
    scripts = sorted(here.glob("bench_*.py"))
    if names:
        scripts = [s for s in scripts if any(n in s.stem for n in names)]
    if not scripts:
        print("bench: no benchmarks yet")
        return 0
    failed = []
    for script in scripts:
        print(f"== {script.stem}", flush=True)
        if subprocess.call([sys.executable, str(script)]) != 0:
            failed.append(script.stem)
    if failed:
        print(f"== bench: {len(failed)} of {len(scripts)} failed (a figure missed its target, or a crash): "
              + ", ".join(failed), flush=True)
        return 1
    print(f"== bench: all {len(scripts)} met their targets", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
