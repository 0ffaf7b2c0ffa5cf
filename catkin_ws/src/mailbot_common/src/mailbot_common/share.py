"""Where a package's data (maps, programs, launch files) is: its share directory, found as roslaunch's
`$(find pkg)` finds it, so the source tree (folders linked into the package) and an install space
both work."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import rospkg


@lru_cache(maxsize=None)
def share_dir(package: str) -> Path:
    try:
        return Path(rospkg.RosPack().get_path(package))
    except rospkg.ResourceNotFound:
        raise RuntimeError(f"{package} is not on ROS_PACKAGE_PATH, so its files cannot be found: "
                           "source env.bash (source tree) or install/setup.bash (install space)") from None
