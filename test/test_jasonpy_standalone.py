"""jasonpy outside the workspace: `pip install catkin_ws/src/jasonpy` into a plain venv with no ROS,
its tools and its own test suite there, and the files catkin_make install puts in the install space.

One venv for the session (pip's cache makes the installs cheap after the first); the package is
installed from a copy, because pip builds in the source tree (build/, *.egg-info) and because a
copy in a temporary folder has no repository conftest.py or pytest.ini above it.
"""
from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List

import pytest

REPO = Path(__file__).resolve().parents[1]
JASONPY = REPO / "catkin_ws" / "src" / "jasonpy"
CONFORMANCE = JASONPY / "test" / "conformance"
SYSTEM_PYTHON = "/usr/bin/python3"
# what jasonpy and its tests may import besides the standard library and jasonpy itself
TEST_ONLY_IMPORTS = {"pytest", "hypothesis"}


@dataclass(frozen=True)
class Venv:
    root: Path
    package: Path       # the copy of catkin_ws/src/jasonpy it was installed from (tests included)
    env: Dict[str, str]

    @property
    def python(self) -> str:
        return str(self.root / "bin" / "python")

    def run(self, *cmd: str, **kw) -> subprocess.CompletedProcess:
        return subprocess.run(list(cmd), capture_output=True, text=True, env=self.env,
                              timeout=kw.pop("timeout", 120), **kw)


def _no_ros_env(bin_dir: Path) -> Dict[str, str]:
    """This environment without what env.bash adds (venv, devel space, ROS, PYTHONPATH)."""
    dropped = ("ROS", "PYTHON", "CATKIN", "CMAKE_PREFIX_PATH", "VIRTUAL_ENV", "LD_LIBRARY_PATH",
               "PKG_CONFIG_PATH")
    env = {k: v for k, v in os.environ.items() if not k.startswith(dropped)}
    env["PATH"] = f"{bin_dir}:/usr/bin:/bin"
    return env


def _pinned(name: str) -> str:
    for line in (REPO / "requirements.txt").read_text().splitlines():
        if line.split("==")[0].strip().lower() == name:
            return line.split("#")[0].strip()
    raise AssertionError(f"{name} is not pinned in requirements.txt")


def _copy_package(dest: Path) -> Path:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "build", "*.egg-info", ".pytest_cache")
    return Path(shutil.copytree(JASONPY, dest / "jasonpy", ignore=ignore))


@pytest.fixture(scope="session")
def venv(tmp_path_factory) -> Venv:
    base = tmp_path_factory.mktemp("jasonpy_standalone")
    package = _copy_package(base)
    root = base / "venv"
    subprocess.run([SYSTEM_PYTHON, "-m", "venv", str(root)], check=True, timeout=120)
    v = Venv(root, package, _no_ros_env(root / "bin"))
    res = v.run(v.python, "-m", "pip", "install", "--disable-pip-version-check", "-q", str(package),
                _pinned("pytest"), _pinned("hypothesis"), timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    return v


def _golden(name: str) -> str:
    return (CONFORMANCE / "golden" / f"{name}.listings.trace").read_text()


def _scenario_args(name: str) -> List[str]:
    s = CONFORMANCE / "scenarios"
    return [str(CONFORMANCE / "listings.asl"), str(s / f"{name}.percepts"),
            "--inbox", str(s / f"{name}.inbox")]


# -- the venv is a plain one ----------------------------------------------------------------------

def test_the_venv_cannot_import_ros_although_the_system_python_can(venv):
    cfg = (venv.root / "pyvenv.cfg").read_text()
    assert re.search(r"^include-system-site-packages = false$", cfg, re.M), cfg
    res = venv.run(venv.python, "-c", "import rospy")
    assert res.returncode != 0 and "No module named 'rospy'" in res.stderr, res.stderr
    # the same environment, outside the venv: Debian's rospy is there, so the venv is what hides it
    system = subprocess.run([SYSTEM_PYTHON, "-c", "import rospy"], capture_output=True, text=True,
                            env=_no_ros_env(Path("/usr/bin")), timeout=60)
    assert system.returncode == 0, system.stderr


def test_jasonpy_is_imported_from_the_venv_not_the_source_tree(venv):
    res = venv.run(venv.python, "-c", "import jasonpy; print(jasonpy.__file__)", cwd="/")
    assert res.returncode == 0, res.stderr
    assert Path(res.stdout.strip()).is_relative_to(venv.root / "lib")


# -- the tools ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["a_full_mission_L", "b_low_battery_mission"])
def test_asl_debug_console_script_reproduces_the_golden_trace(venv, name):
    res = venv.run(str(venv.root / "bin" / "asl_debug"), *_scenario_args(name))
    assert res.returncode == 0, res.stderr
    assert res.stdout == _golden(name)


def test_python_m_asl_debug_reproduces_the_golden_trace(venv):
    res = venv.run(venv.python, "-m", "jasonpy.asl_debug", *_scenario_args("k_two_missions_L"),
                   "--agent-name", "0")
    assert res.returncode == 0, res.stderr
    assert res.stdout == _golden("k_two_missions_L")


def test_kqml_plans_ship_with_the_package(venv):
    # tell/untell from other agents run through the KQML plans (stdlib/kqml_plans.asl), package data
    lang = CONFORMANCE / "language"
    res = venv.run(str(venv.root / "bin" / "asl_debug"), str(lang / "msg_tell_untell.asl"),
                   str(lang / "msg_tell_untell.percepts"), "--inbox", str(lang / "msg_tell_untell.inbox"))
    assert res.returncode == 0, res.stderr
    assert res.stdout == (lang / "msg_tell_untell.trace").read_text()
    where = venv.run(venv.python, "-c", "import jasonpy.stdlib, pathlib; "
                     "print(pathlib.Path(jasonpy.stdlib.__file__).parent / 'kqml_plans.asl')")
    assert Path(where.stdout.strip()).is_file()
    assert Path(where.stdout.strip()).is_relative_to(venv.root / "lib")


def test_check_asl_console_script(venv, tmp_path):
    ok = venv.run(str(venv.root / "bin" / "check_asl"), str(CONFORMANCE / "listings.asl"))
    assert ok.returncode == 0, ok.stderr
    assert re.fullmatch(rf"{re.escape(str(CONFORMANCE / 'listings.asl'))}: \d+ plans\n", ok.stdout)
    bad = tmp_path / "typeset.asl"
    bad.write_text("+!g : a and b <- x.\n")
    refused = venv.run(str(venv.root / "bin" / "check_asl"), str(bad))
    assert refused.returncode == 1
    assert f"{bad}:1:9: expected '.' but found 'and'" in refused.stderr


# -- its own tests, with no ROS and no repository configuration -----------------------------------

def test_jasonpy_test_suite_passes_in_the_plain_venv(venv):
    pkg = venv.package
    res = venv.run(venv.python, "-m", "pytest", "-q", "-c", str(pkg / "pyproject.toml"),
                   "--rootdir", str(pkg), str(pkg / "test"), cwd=str(pkg), timeout=600)
    summary = res.stdout.strip().splitlines()[-1] if res.stdout.strip() else ""
    assert res.returncode == 0, res.stdout[-4000:] + res.stderr[-2000:]
    # every test ran and passed: none skipped, none deselected for want of something
    assert re.fullmatch(r"(\d+) passed(, \d+ warnings?)? in .*", summary), summary
    assert int(summary.split()[0]) >= 100, summary


def _top_level_imports(path: Path) -> set:
    tree = ast.parse(path.read_text(), str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


@pytest.mark.parametrize("folder, allowed", [("src", set()), ("test", TEST_ONLY_IMPORTS)])
def test_jasonpy_imports_only_the_standard_library_and_itself(folder, allowed):
    # pyproject.toml declares no dependency: the code must need none (tests: pytest and hypothesis)
    files = sorted((JASONPY / folder).rglob("*.py"))
    assert files
    foreign = {}
    for f in files:
        extra = _top_level_imports(f) - set(sys.stdlib_module_names) - {"jasonpy"} - allowed
        if extra:
            foreign[str(f.relative_to(JASONPY))] = sorted(extra)
    assert foreign == {}


# -- catkin_make install ------------------------------------------------------------------------

def test_catkin_install_puts_the_package_data_in_the_install_space(tmp_path):
    # the command catkin's python_distutils_install.sh runs for this package (catkin_python_setup),
    # into a scratch root; the installed copy then runs on Debian's python with no ROS
    package = _copy_package(tmp_path)
    build, root, prefix = tmp_path / "build", tmp_path / "root", "/install"
    site = root / "install" / "lib" / "python3" / "dist-packages"
    build.mkdir()
    site.mkdir(parents=True)
    res = subprocess.run([sys.executable, "setup.py", "egg_info", "--egg-base", str(build),
                          "build", "--build-base", str(build), "install", f"--root={root}",
                          "--install-layout=deb", f"--prefix={prefix}", f"--install-scripts={prefix}/bin"],
                         cwd=package, capture_output=True, text=True, timeout=120,
                         env=dict(os.environ, PYTHONPATH=f"{site}:{os.environ.get('PYTHONPATH', '')}",
                                  CATKIN_BINARY_DIR=str(build)))
    assert res.returncode == 0, res.stdout + res.stderr
    assert "would be ignored" not in res.stderr   # package.xml and pyproject.toml agree
    assert (site / "jasonpy" / "stdlib" / "kqml_plans.asl").is_file()
    env = dict(_no_ros_env(Path("/usr/bin")), PYTHONPATH=str(site))
    where = subprocess.run([SYSTEM_PYTHON, "-c", "import jasonpy; print(jasonpy.__file__)"],
                           capture_output=True, text=True, env=env, cwd="/", timeout=60)
    assert Path(where.stdout.strip()).is_relative_to(site), where.stderr
    lang = CONFORMANCE / "language"
    run = subprocess.run([SYSTEM_PYTHON, "-m", "jasonpy.asl_debug", str(lang / "msg_tell_untell.asl"),
                          str(lang / "msg_tell_untell.percepts"), "--inbox",
                          str(lang / "msg_tell_untell.inbox")],
                         capture_output=True, text=True, env=env, cwd="/", timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout == (lang / "msg_tell_untell.trace").read_text()
