"""Which way the robot faces, from how a post's QR code is turned in the camera frame.

A robot put down on a post (the start of its day, a respawned sensor node with nothing saved) has
no previous post, so the navigator cannot tell which way it faces and sends it "forward", which is
the wrong edge as often as not: a whole edge out and back. The code on the floor tells it: the
posts' sheets are laid with their top edge toward the map's +y (as `mailbot_sim` draws them), the
decoder gives the code's own corners, and the code's "up" in the frame is the map's +y seen from
the robot.

The camera looks ahead and down, so the frame is only near to a plan view (foreshortened along the
robot's axis, by under 10 degrees here); the navigator snaps the estimate to the post's nearest tape
(`navigation.facing_tape`), so a few degrees do not matter.
"""
from __future__ import annotations

import math
from typing import Sequence, Tuple

from jasonpy import wire
from jasonpy.syntax.terms import Num

CODE_UP_YAW = math.pi / 2.0    # map bearing of a code's top edge: the sheets are laid with it toward +y


def robot_yaw(corners: Sequence[Tuple[float, float]], code_up_yaw: float = CODE_UP_YAW) -> float:
    """The robot's map yaw (radians, counter-clockwise from +x) from the code's corners in the frame
    (top-left, top-right, bottom-right, bottom-left, pixels with u right and v down).

    Image up is the robot's forward (+x) and image right its right (-y), so a frame vector (du, dv)
    is (-dv, -du) in the robot's frame; the code's up seen at angle alpha there means the robot faces
    code_up_yaw - alpha."""
    (tl, tr, br, bl) = corners[:4]
    # both sides of the code, bottom to top: one side's corner error averages out with the other's
    du = (tl[0] - bl[0]) + (tr[0] - br[0])
    dv = (tl[1] - bl[1]) + (tr[1] - br[1])
    alpha = math.atan2(-du, -dv)
    return math.atan2(math.sin(code_up_yaw - alpha), math.cos(code_up_yaw - alpha))


def facing_literal(post: str, yaw: float) -> str:
    """`facing(POST,DEG)`: the robot on POST faces DEG degrees (integer, counter-clockwise from +x)."""
    return str(wire.literal("facing", post, int(round(math.degrees(yaw))) % 360))


def parse_facing(text: str) -> Tuple[str, float]:
    """(post, yaw in radians) from ``facing(POST,DEG)``; WireError for anything else."""
    lit = wire.parse_literal(text)
    if lit.functor != "facing" or len(lit.args) != 2 or lit.neg:
        raise wire.WireError(f"expected facing(POST,DEGREES), got {text!r}")
    deg = lit.args[1]
    if not isinstance(deg, Num) or not math.isfinite(deg.val):
        raise wire.WireError(f"facing: degrees must be a number, got {deg} in {text!r}")
    return wire.atom_arg(lit, 0), math.radians(deg.val)
