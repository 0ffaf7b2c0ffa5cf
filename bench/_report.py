"""The bench scripts' one way to print a figure beside its target and to fail when it misses.

Every figure line reads ``name: value (target ...) ok`` or ``... MISS``, so `make bench` output can
be scanned by eye or by grep, and a script ends with ``sys.exit(card.exit_code())``: non-zero as
soon as one figure missed, which is what makes `make bench` (bench/run.py) fail.

    card = Scorecard()
    card.at_most("cycle_median_us", 14.2, 20, detail="a_full_mission_L")
    card.at_least("decode_frames_per_s", 81000, 6600, fmt="{:.0f}")
    card.within("memory_growth_pct", 1.3, -5, 5, fmt="{:+.1f}")
    card.expect("1khz_keeps_up", "yes" if ok else "NO", ok, "yes")
    card.info("relay_p50_ms", "0.210", "the floor")
    sys.exit(card.exit_code())
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import List, Optional, TextIO


@dataclass(frozen=True)
class Figure:
    name: str
    shown: str     # the value as printed
    target: str    # e.g. "<= 20", "yes"
    ok: bool
    detail: str = ""

    def line(self) -> str:
        detail = f"; {self.detail}" if self.detail else ""
        return f"{self.name}: {self.shown} (target {self.target}{detail}) {'ok' if self.ok else 'MISS'}"


@dataclass
class Scorecard:
    """Figures of one bench script, printed as they come; `exit_code()` is 1 if any missed."""
    out: TextIO = field(default_factory=lambda: sys.stdout)
    figures: List[Figure] = field(default_factory=list)

    def expect(self, name: str, shown: str, ok: bool, target: str, detail: str = "") -> bool:
        """A figure whose pass/fail the caller decided (e.g. a yes/no, or a target computed in the run)."""
        fig = Figure(name, shown, target, bool(ok), detail)
        self.figures.append(fig)
        print(fig.line(), file=self.out, flush=True)
        return fig.ok

    def at_most(self, name: str, value: float, target: float, fmt: str = "{:.1f}", detail: str = "",
                target_fmt: Optional[str] = None) -> bool:
        return self.expect(name, fmt.format(value), value <= target,
                           f"<= {(target_fmt or fmt).format(target)}", detail)

    def at_least(self, name: str, value: float, target: float, fmt: str = "{:.1f}", detail: str = "",
                 target_fmt: Optional[str] = None) -> bool:
        return self.expect(name, fmt.format(value), value >= target,
                           f">= {(target_fmt or fmt).format(target)}", detail)

    def within(self, name: str, value: float, low: float, high: float, fmt: str = "{:.1f}",
               detail: str = "") -> bool:
        return self.expect(name, fmt.format(value), low <= value <= high,
                           f"within [{fmt.format(low)}, {fmt.format(high)}]", detail)

    def info(self, name: str, shown: str, why: str = "") -> None:
        """A figure printed for comparison only (a floor, the paper's number): it cannot miss."""
        print(f"{name}: {shown}" + (f" ({why})" if why else ""), file=self.out, flush=True)

    @property
    def misses(self) -> List[Figure]:
        return [f for f in self.figures if not f.ok]

    def exit_code(self) -> int:
        """0 when every figure met its target; else 1, after one line naming the misses."""
        if not self.figures:
            print("bench: no figure was measured", file=self.out, flush=True)
            return 1
        if self.misses:
            print(f"bench: {len(self.misses)} of {len(self.figures)} figures missed their target: "
                  + ", ".join(f.name for f in self.misses), file=self.out, flush=True)
            return 1
        return 0
