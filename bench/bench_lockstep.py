#!/usr/bin/env python3
"""Lockstep speed: the Figure 6 mission in one process on one core, every camera frame rendered and
decoded; and the two QR decoders on the frames the simulated camera renders."""
from __future__ import annotations

import math
import os
import random
import statistics
import sys
import time

from mailbot_perception.maps import default_map_path, load_map
from mailbot_perception.qr_camera import make_decoder
from mailbot_sim.camera import CameraRenderer
from mailbot_sim.kinematics import Pose
from mailbot_sim.lockstep import TrialSpec, run_trial

from _report import Scorecard

FIGURE6 = TrialSpec(battery=0.28, drain_factor=60.0, charge_factor=200.0)


def rendered_frames(n: int = 400, seed: int = 0):
    """(frame, text expected) as the sim renders them round the posts: half with a code fully in view."""
    world = load_map(str(default_map_path()))
    camera = CameraRenderer(seed=seed)
    rng = random.Random(seed)
    posts = list(world.posts.values())
    frames = []
    while len(frames) < n:
        post = rng.choice(posts)
        pose = Pose(post.x + rng.uniform(-0.05, 0.05), post.y + rng.uniform(-0.05, 0.05), rng.uniform(-math.pi, math.pi))
        shown = post if len(frames) % 2 == 0 and camera.fully_in_view(pose, post) else None
        if len(frames) % 2 == 0 and shown is None:
            continue
        frames.append((camera.render(pose, shown).copy(), shown.qr if shown else None))
    return frames


def bench_decoder(name: str, frames):
    decoder = make_decoder(name)
    times, right = [], 0
    for frame, text in frames:
        d = decoder.decode(frame)
        times.append(d.ms)
        right += d.text == text
    return statistics.mean(times), right / len(frames)


def main() -> int:
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})   # one core, as the target says
    card = Scorecard()
    frames = rendered_frames()
    zx_ms, zx_rate = bench_decoder("zxing", frames)
    cv_ms, cv_rate = bench_decoder("opencv", frames)
    card.at_most("qr_decode_ms_per_rendered_frame_zxing", zx_ms, 1.0, fmt="{:.2f}", target_fmt="{:g}",
                 detail=f"mean over {len(frames)} 320x240 frames, half with a code")
    card.info("qr_decode_ms_per_rendered_frame_opencv", f"{cv_ms:.2f}", "QRCodeDetector, the decoder it replaced")
    card.expect("qr_read_rate_zxing_vs_opencv", f"{100 * zx_rate:.1f} % vs {100 * cv_rate:.1f} %",
                zx_rate >= cv_rate, "zxing >= opencv")
    walls, cpus = [], []
    result = None
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        result = run_trial(FIGURE6)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
        if not result.delivered:
            break
    card.expect("lockstep_figure6_delivered", "yes" if result.delivered else f"NO ({result.reason})",
                result.delivered, "yes")
    # CPU seconds of this process, pinned to one core: what the run costs a core of its own, which
    # its wall time is only when nothing else shares that core (the 2 cores here are shared)
    best = min(cpus)
    card.at_most("lockstep_figure6_s_on_one_core", best, 2.0, fmt="{:.2f}", target_fmt="{:g}",
                 detail=f"CPU s, best of {len(cpus)}; {result.sim_time:.1f} s simulated, {result.frames} "
                        f"frames rendered and decoded, {result.cycles} reasoning cycles")
    card.at_least("lockstep_figure6_x_real_time", result.sim_time / best, 50.0, fmt="{:.0f}", target_fmt="{:g}")
    card.info("lockstep_figure6_wall_s", f"{min(walls):.2f}", "best of the same runs, on the shared core")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
