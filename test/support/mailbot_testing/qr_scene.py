"""Draws a post's QR code into a camera frame as the robot's camera sees it on the floor.

For tests and benchmarks: a real, decodable code on a sheet of paper, rotated and foreshortened by a
perspective warp onto a noisy floor, so the decoder is exercised on what a tilted camera gives. The
code and the warp are the simulator's camera's (mailbot_sim.camera), posed here in image terms
(size, turn, tilt in pixels) rather than from a robot pose on a map.
"""
from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np

from mailbot_sim.camera import code_sheet, draw_sheet


def draw_qr_frame(text: Optional[str], width: int = 320, height: int = 240, size: float = 110.0,
                  centre: Optional[Tuple[float, float]] = None, rotation_deg: float = 15.0,
                  tilt: float = 0.2, floor: int = 110, noise: float = 6.0, seed: int = 0) -> np.ndarray:
    """A grey (height, width) frame with the code for `text` (None: bare floor).

    `size` is the sheet's side in pixels, `rotation_deg` its turn in the image, `tilt` how much
    narrower its far edge looks than its near edge (the camera looks down at an angle).
    """
    import cv2
    rng = np.random.default_rng(seed)
    frame = np.clip(rng.normal(floor, noise, (height, width)), 0, 255).astype(np.uint8)
    if text is None:
        return frame
    # black on white with the standard 4-module quiet zone, error level M: a printed test sheet
    sheet = code_sheet(text, module_px=8, border_modules=4, dark=0, light=255, error="m")
    sheet = np.clip(sheet + rng.normal(0, noise / 2, sheet.shape), 0, 255).astype(np.uint8)  # paper grain
    n = sheet.shape[0]
    cx, cy = centre if centre else (width / 2.0, height / 2.0)
    half, far = size / 2.0, size / 2.0 * (1.0 - tilt)
    corners = np.array([[-far, -half], [far, -half], [half, half], [-half, half]])  # far edge on top
    a = math.radians(rotation_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    dst = (corners @ rot.T + [cx, cy]).astype(np.float32)
    src = np.array([[0, 0], [n, 0], [n, n], [0, n]], dtype=np.float32)
    return draw_sheet(frame, sheet, cv2.getPerspectiveTransform(src, dst))
