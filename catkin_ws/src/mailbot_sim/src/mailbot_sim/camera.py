"""The downward-looking camera: which post's QR code is in view, and frames with it drawn in perspective."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

import cv2
import numpy as np
import segno

from mailbot_perception.maps import Post

from .kinematics import Pose


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera on the robot, pitched down at the floor.

    The paper mounts it ten inches (0.254 m) above the floor. `view_x` is where the optical axis meets
    the floor, in metres ahead of the wheel axle: near the axle, so a post is in view while the robot
    stands on it (and turning there swings the line sensor bar over the crossing tape).
    """
    width: int = 320
    height: int = 240
    focal_px: float = 260.0
    camera_height: float = 0.254
    pitch_deg: float = 70.0  # below the horizon; 90 looks straight down
    view_x: float = -0.02
    view_y: float = 0.0

    def rotation(self) -> np.ndarray:
        """Columns: the camera's x (image right), y (image down), z (optical axis) in the robot frame."""
        p = math.radians(self.pitch_deg)
        z = np.array([math.cos(p), 0.0, -math.sin(p)])
        x = np.array([0.0, -1.0, 0.0])
        return np.stack([x, np.cross(z, x), z], axis=1)

    def position(self) -> np.ndarray:
        """The camera's centre in the robot frame (x ahead, y left, z up)."""
        back = self.camera_height / math.tan(math.radians(self.pitch_deg))
        return np.array([self.view_x - back, self.view_y, self.camera_height])

    def intrinsics(self) -> np.ndarray:
        return np.array([[self.focal_px, 0.0, self.width / 2.0],
                         [0.0, self.focal_px, self.height / 2.0],
                         [0.0, 0.0, 1.0]])

    def robot_floor_homography(self) -> np.ndarray:
        """Maps homogeneous floor points (x, y, 1) of the robot frame to pixels."""
        rt = self.rotation().T
        return self.intrinsics() @ np.column_stack([rt[:, 0], rt[:, 1], -rt @ self.position()])

    def footprint(self) -> Tuple[Tuple[float, float], float]:
        """Centre (robot frame) and radius of a circle holding all the floor the image shows."""
        inv = np.linalg.inv(self.robot_floor_homography())
        corners = []
        for u, v in ((0, 0), (self.width, 0), (0, self.height), (self.width, self.height)):
            p = inv @ (u, v, 1.0)
            if p[2] <= 1e-9:
                raise ValueError("camera sees above the horizon: raise pitch_deg or lower focal_px")
            corners.append(p[:2] / p[2])
        pts = np.array(corners)
        centre = pts.mean(axis=0)
        return (float(centre[0]), float(centre[1])), float(np.sqrt(((pts - centre) ** 2).sum(axis=1)).max())


def _pose_matrix_inverse(pose: Pose) -> np.ndarray:
    """Map floor -> robot floor, as a 3x3 homogeneous transform."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return np.array([[c, s, -(c * pose.x + s * pose.y)],
                     [-s, c, -(-s * pose.x + c * pose.y)],
                     [0.0, 0.0, 1.0]])


def code_sheet(text: str, module_px: int = 10, border_modules: int = 2, dark: int = 20, light: int = 235,
               error: Optional[str] = None) -> np.ndarray:
    """The QR code of `text` printed on a sheet (quiet zone of `border_modules`), as a grey image.

    The one QR renderer: the simulated camera draws it, and so do the test scenes (mailbot_testing).
    """
    # make_qr, not make: segno picks Micro QR for short texts, which OpenCV cannot read
    matrix = np.pad(np.array(segno.make_qr(text, error=error).matrix, dtype=np.uint8), border_modules)
    img = np.where(matrix == 1, dark, light).astype(np.uint8)
    return np.repeat(np.repeat(img, module_px, axis=0), module_px, axis=1)


def draw_sheet(frame: np.ndarray, sheet: np.ndarray, sheet_to_frame: np.ndarray) -> np.ndarray:
    """Draws `sheet` into `frame` in place through a homography (sheet pixel -> frame pixel); the
    frame shows through everywhere else. Returns the frame.

    Only the sheet's bounding box is warped (a quarter of the frame or less, and most of the
    render's cost), when the whole sheet lies in front of the camera.
    """
    n_rows, n_cols = sheet.shape[:2]
    corners = np.array([[0, 0, 1], [n_cols, 0, 1], [n_cols, n_rows, 1], [0, n_rows, 1]], dtype=float) @ sheet_to_frame.T
    height, width = frame.shape[:2]
    if (corners[:, 2] > 1e-9).all():
        uv = corners[:, :2] / corners[:, 2:3]
        x0, y0 = (max(0, int(np.floor(v)) - 1) for v in uv.min(axis=0))
        x1, y1 = min(width, int(np.ceil(uv[:, 0].max())) + 2), min(height, int(np.ceil(uv[:, 1].max())) + 2)
        if x0 >= x1 or y0 >= y1:
            return frame
        shift = np.array([[1.0, 0.0, -x0], [0.0, 1.0, -y0], [0.0, 0.0, 1.0]])
        cv2.warpPerspective(sheet, shift @ sheet_to_frame, (x1 - x0, y1 - y0), dst=frame[y0:y1, x0:x1],
                            flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_TRANSPARENT)
        return frame
    cv2.warpPerspective(sheet, sheet_to_frame, (width, height), dst=frame,
                        flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_TRANSPARENT)
    return frame


class CodeImages:
    """Each post's QR code as a cached grey image (white sheet with a quiet zone)."""

    def __init__(self, module_px: int = 10, border_modules: int = 2) -> None:
        self.module_px = module_px
        self.border = border_modules
        self._cache: Dict[str, np.ndarray] = {}

    def image(self, text: str) -> np.ndarray:
        img = self._cache.get(text)
        if img is None:
            img = self._cache[text] = code_sheet(text, self.module_px, self.border)
        return img


class CameraRenderer:
    """Renders mono8 frames of the floor under the camera, with the QR code of a post in view."""

    def __init__(self, model: CameraModel = CameraModel(), code_size: float = 0.12,
                 seed: int = 0, textures: int = 4, floor_texture: bool = True) -> None:
        self.model = model
        self.code_size = code_size  # side of the printed sheet, quiet zone included (m)
        self.codes = CodeImages()
        self._h_robot = model.robot_floor_homography()
        self.view_centre, self.view_radius = model.footprint()
        rng = np.random.default_rng(seed)
        # A plain floor makes frames that compress to almost nothing (small golden bags); the
        # textured one is the default because it is what makes QR detection earn its keep.
        self._floors = ([self._floor_texture(rng) for _ in range(textures)] if floor_texture
                        else [np.full((model.height, model.width), 120, dtype=np.uint8)])
        self._next_floor = 0
        self.frame = np.empty((model.height, model.width), dtype=np.uint8)

    def _floor_texture(self, rng: np.random.Generator) -> np.ndarray:
        coarse = rng.normal(0.0, 18.0, (self.model.height // 8 + 1, self.model.width // 8 + 1))
        blotches = cv2.resize(coarse, (self.model.width, self.model.height), interpolation=cv2.INTER_LINEAR)
        grain = rng.normal(0.0, 6.0, (self.model.height, self.model.width))
        return np.clip(120.0 + blotches + grain, 0, 255).astype(np.uint8)

    def homography(self, pose: Pose) -> np.ndarray:
        """Map floor (x, y, 1) -> pixel for the robot at `pose`."""
        return self._h_robot @ _pose_matrix_inverse(pose)

    def sheet_corners(self, post: Post) -> np.ndarray:
        """The code sheet's corners on the floor, centred on the post, aligned with the map axes."""
        h = self.code_size / 2.0
        return np.array([[post.x - h, post.y + h], [post.x + h, post.y + h],
                         [post.x + h, post.y - h], [post.x - h, post.y - h]])

    def fully_in_view(self, pose: Pose, post: Post, h: Optional[np.ndarray] = None, margin: float = 2.0) -> bool:
        """Whether the whole sheet of `post` projects inside the image (a cut code cannot be read)."""
        h = self.homography(pose) if h is None else h
        pts = np.column_stack([self.sheet_corners(post), np.ones(4)]) @ h.T
        if (pts[:, 2] <= 1e-9).any():
            return False
        uv = pts[:, :2] / pts[:, 2:3]
        return bool((uv[:, 0] >= margin).all() and (uv[:, 0] <= self.model.width - margin).all()
                    and (uv[:, 1] >= margin).all() and (uv[:, 1] <= self.model.height - margin).all())

    def view_circle(self, pose: Pose) -> Tuple[float, float, float]:
        """(x, y, radius) on the map floor of a circle that holds the camera's whole view."""
        cx, cy = pose.forward(*self.view_centre)
        return cx, cy, self.view_radius + self.code_size

    def render(self, pose: Pose, post: Optional[Post]) -> np.ndarray:
        """The frame at `pose` with `post`'s code drawn (or plain floor when None); reuses one buffer."""
        np.copyto(self.frame, self._floors[self._next_floor])
        self._next_floor = (self._next_floor + 1) % len(self._floors)
        if post is not None:
            img = self.codes.image(post.qr)
            n = img.shape[0]
            corners = self.sheet_corners(post)
            # code pixel (col, row) -> floor: row 0 is the sheet's +y edge, as seen from above
            a = np.array([[(corners[1, 0] - corners[0, 0]) / n, 0.0, corners[0, 0]],
                          [0.0, (corners[3, 1] - corners[0, 1]) / n, corners[0, 1]],
                          [0.0, 0.0, 1.0]])
            draw_sheet(self.frame, img, self.homography(pose) @ a)
        return self.frame
