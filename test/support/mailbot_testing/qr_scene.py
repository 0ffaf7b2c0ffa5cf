"""Draws a post's QR code into a camera frame as the robot's camera sees it on the floor.

For tests, benchmarks and the simulator: a real, decodable code (segno `make_qr`, never Micro QR,
which OpenCV cannot read) on a sheet of paper, rotated and foreshortened by a perspective warp onto
a noisy floor, so the decoder is exercised on what a tilted camera gives.
"""
from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np


def qr_image(text: str, module_px: int = 8, border: int = 4) -> np.ndarray:
    """The code as a grey uint8 image: black modules on white, with its quiet zone."""
    import segno
    matrix = np.array(segno.make_qr(text, error="m").matrix, dtype=np.uint8)
    matrix = np.pad(matrix, border)
    return np.where(np.kron(matrix, np.ones((module_px, module_px), dtype=np.uint8)) > 0, 0, 255).astype(np.uint8)


def draw_qr_frame(text: Optional[str], width: int = 320, height: int = 240, size: float = 110.0,
                  centre: Optional[Tuple[float, float]] = None, rotation_deg: float = 15.0,
                  tilt: float = 0.2, floor: int = 110, noise: float = 6.0, seed: int = 0) -> np.ndarray:
    """A grey (height, width) frame with the code for `text` (None: bare floor).

    `size` is the sheet's side in pixels, `rotation_deg` its turn in the image, `tilt` how much
    narrower its far edge looks than its near edge (the camera looks down at an angle).
    """
    rng = np.random.default_rng(seed)
    frame = np.clip(rng.normal(floor, noise, (height, width)), 0, 255).astype(np.uint8)
    if text is None:
        return frame
    sheet = qr_image(text)
    n = sheet.shape[0]
    cx, cy = centre if centre else (width / 2.0, height / 2.0)
    half, far = size / 2.0, size / 2.0 * (1.0 - tilt)
    corners = np.array([[-far, -half], [far, -half], [half, half], [-half, half]])  # far edge on top
    a = math.radians(rotation_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    dst = (corners @ rot.T + [cx, cy]).astype(np.float32)
    src = np.array([[0, 0], [n, 0], [n, n], [0, n]], dtype=np.float32)
    import cv2
    h = cv2.getPerspectiveTransform(src, dst)
    warped = cv2.warpPerspective(sheet, h, (width, height), flags=cv2.INTER_LINEAR, borderValue=0)
    mask = cv2.warpPerspective(np.full_like(sheet, 255), h, (width, height), flags=cv2.INTER_NEAREST)
    paper = np.clip(warped.astype(np.int16) + rng.normal(0, noise / 2, warped.shape), 0, 255).astype(np.uint8)
    frame[mask > 0] = paper[mask > 0]
    return frame
