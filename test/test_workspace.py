"""The workspace's shape and its set-up script: what every later issue stands on."""
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ["jasonpy", "mailbot_agent", "mailbot_perception", "mailbot_actions", "create_driver", "mailbot_sim",
            "mailbot_report", "mailbot_common", "mailbot_service", "mailbot_web"]
ROS_FREE = {"jasonpy", "mailbot_report"}   # pure Python: no rospy anywhere in their code


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_is_format3_catkin_python_package(pkg):
    root = REPO / "catkin_ws" / "src" / pkg
    manifest = ET.parse(root / "package.xml").getroot()
    assert manifest.get("format") == "3"
    assert manifest.findtext("name") == pkg
    deps = {e.text for e in manifest if e.tag in ("depend", "exec_depend", "build_depend")}
    assert ("rospy" in deps) == (pkg not in ROS_FREE)
    assert "catkin_python_setup()" in (root / "CMakeLists.txt").read_text()
    assert "package_dir={\"\": \"src\"}" in (root / "setup.py").read_text()
    assert (root / "src" / pkg / "__init__.py").is_file()


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_imports_from_the_devel_space(pkg):
    # Imported in a fresh interpreter so it is the devel space's path, not pytest's rootdir, that finds it.
    # catkin's devel stub extends __path__ to the package's src/ (catkin_python_setup at work).
    out = subprocess.run(["python3", "-c", f"import {pkg}; print('\\n'.join({pkg}.__path__))"],
                         capture_output=True, text=True, check=True, cwd="/")
    paths = [Path(p) for p in out.stdout.split()]
    assert REPO / "catkin_ws" / "src" / pkg / "src" / pkg in paths


def test_setup_refuses_an_unsupported_os_with_one_clear_line(tmp_path):
    fake = tmp_path / "os-release"
    fake.write_text('ID=fedora\nVERSION_ID="40"\nPRETTY_NAME="Fedora Linux 40"\n')
    before = sorted(p.name for p in (REPO / ".venv").iterdir())
    res = subprocess.run([str(REPO / "scripts" / "setup.sh")], capture_output=True, text=True,
                         env=dict(os.environ, MAILBOT_OS_RELEASE=str(fake)))
    assert res.returncode != 0
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "unsupported OS 'Fedora Linux 40'" in lines[0]
    assert sorted(p.name for p in (REPO / ".venv").iterdir()) == before  # the venv was not touched


def test_setup_is_a_quick_no_op_when_nothing_is_missing():
    res = subprocess.run([str(REPO / "scripts" / "setup.sh")], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout == "", res.stdout      # it only checked: every install or build step says so


def test_env_bash_gives_the_project_environment():
    script = f"cd {REPO} && source env.bash && python3 -c 'import sys; print(sys.prefix)' " \
             "&& echo $ROS_HOME && echo $ROS_HOSTNAME && command -v rosrun roslaunch rostopic rosbag"
    out = subprocess.run(["bash", "-c", script], capture_output=True, text=True, check=True,
                         env={"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")})
    prefix, ros_home, hostname, *tools = out.stdout.split()
    assert Path(prefix) == REPO / ".venv"
    assert Path(ros_home) == REPO / ".ros_home"
    assert hostname == "localhost"
    assert len(tools) == 4


# Python modules that are catkin packages of ROS itself, by import name (the rest of an import is a
# Python library, which package.xml names by its rosdep key where one exists).
ROS_PACKAGES = {"rospy", "std_msgs", "geometry_msgs", "sensor_msgs", "nav_msgs", "visualization_msgs",
                "diagnostic_msgs", "rosgraph_msgs", "tf2_ros", "cv_bridge", "rosbag", "roslaunch", "rosgraph"}


def imported_top_levels(root: Path):
    """Top-level names imported by the package's code (src/ and nodes/), with the first file:line."""
    import ast
    found = {}
    files = [f for f in (root / "src").rglob("*.py")] + [f for f in (root / "nodes").glob("*") if f.is_file()]
    for f in files:
        tree = ast.parse(f.read_text(), str(f))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            for n in names:
                found.setdefault(n.split(".")[0], f"{f.relative_to(REPO)}:{node.lineno}")
    return found


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_xml_declares_every_package_its_code_imports(pkg):
    root = REPO / "catkin_ws" / "src" / pkg
    manifest = ET.parse(root / "package.xml").getroot()
    declared = {e.text for e in manifest if e.tag in ("depend", "exec_depend", "build_depend")}
    catkin_packages = set(PACKAGES) | ROS_PACKAGES
    imported = imported_top_levels(root)
    missing = {name: where for name, where in imported.items()
               if name in catkin_packages and name != pkg and name not in declared}
    assert not missing, f"{pkg}/package.xml does not declare: " + ", ".join(f"{n} ({w})" for n, w in missing.items())
    if pkg in ROS_FREE:
        assert not set(imported) & ROS_PACKAGES, imported
