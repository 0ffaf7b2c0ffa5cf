"""bench/_report.py and bench/run.py: a figure that misses its target fails its script and `make bench`."""
import importlib.util
import io
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[1] / "bench"


def _load(name):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", BENCH / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module   # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_every_figure_met_exits_zero_and_prints_ok():
    out = io.StringIO()
    card = _load("_report").Scorecard(out)
    assert card.at_most("cycle_median_us", 14.25, 20, target_fmt="{:g}")
    assert card.at_least("decode_frames_per_s", 81234, 6600, fmt="{:.0f}")
    assert card.within("memory_growth_pct", -0.4, -5, 5, fmt="{:+.1f}")
    card.info("relay_p50_ms", "0.210", "the floor")
    assert card.exit_code() == 0
    assert out.getvalue().splitlines() == [
        "cycle_median_us: 14.2 (target <= 20) ok",
        "decode_frames_per_s: 81234 (target >= 6600) ok",
        "memory_growth_pct: -0.4 (target within [-5.0, +5.0]) ok",
        "relay_p50_ms: 0.210 (the floor)",
    ]


def test_one_miss_exits_non_zero_and_names_it():
    out = io.StringIO()
    card = _load("_report").Scorecard(out)
    card.at_most("cycle_median_us", 70.9, 20, target_fmt="{:g}", detail="cache cold")
    card.at_least("sim_steps_per_s", 9000, 5000, fmt="{:.0f}")
    assert not card.expect("keeps_up", "NO", False, "yes")
    assert card.exit_code() == 1
    lines = out.getvalue().splitlines()
    assert lines[0] == "cycle_median_us: 70.9 (target <= 20; cache cold) MISS"
    assert lines[1].endswith(") ok") and lines[2] == "keeps_up: NO (target yes) MISS"
    assert lines[-1] == "bench: 2 of 3 figures missed their target: cycle_median_us, keeps_up"


def test_a_script_that_measured_nothing_fails():
    out = io.StringIO()
    assert _load("_report").Scorecard(out).exit_code() == 1 and "no figure" in out.getvalue()


def test_run_fails_when_one_bench_misses(tmp_path):
    (tmp_path / "_report.py").write_text((BENCH / "_report.py").read_text())
    (tmp_path / "bench_good.py").write_text(
        "import sys\nfrom _report import Scorecard\nc = Scorecard()\nc.at_most('x', 1, 2)\nsys.exit(c.exit_code())\n")
    (tmp_path / "bench_bad.py").write_text(
        "import sys\nfrom _report import Scorecard\nc = Scorecard()\nc.at_most('y', 3, 2)\nsys.exit(c.exit_code())\n")
    run = _load("run")
    code = f"import sys; sys.path.insert(0, {str(BENCH)!r}); import run; sys.exit(run.main([], __import__('pathlib').Path({str(tmp_path)!r})))"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "y: 3.0 (target <= 2.0) MISS" in r.stdout and "x: 1.0 (target <= 2.0) ok" in r.stdout
    assert r.stdout.splitlines()[-1].endswith("failed (a figure missed its target, or a crash): bench_bad")
    good = subprocess.run([sys.executable, "-c", code.replace("run.main([]", "run.main(['good']")],
                          capture_output=True, text=True, timeout=60)
    assert good.returncode == 0 and "all 1 met their targets" in good.stdout
    assert run.main(["nosuch"], tmp_path) == 0   # nothing named: nothing to fail
