"""The Create 2's BRC (baud rate change) line, driven from a GPIO pin through its sysfs value file.

The OI spec: a low pulse on BRC wakes the robot from sleep, and pulsing it low once a minute keeps
the robot from sleeping (it sleeps after 5 minutes in Passive mode, also on the dock, after which
the OI stops answering until woken). The pin is exported and set to output by the system (udev or
`gpio export`); this only writes "0"/"1" to its value file, e.g. /sys/class/gpio/gpio23/value.
Time is the caller's: `tick(now)` ends a pulse and starts the keep-awake ones. No rospy.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional


@dataclass
class BrcLine:
    value_path: Path
    pulse_s: float = 1.0          # the spec asks for at least 500 ms low
    keepalive_s: float = 60.0
    log: Callable[[str], None] = lambda msg: None
    pulses: int = 0
    write_errors: int = 0
    _low_since: Optional[float] = None
    _last_pulse: Optional[float] = None

    def pulse(self, now: float) -> None:
        """Start a low pulse now (a wake-up); `tick` ends it."""
        if self._low_since is not None:
            return
        if self._write("0"):
            self._low_since = now
            self._last_pulse = now
            self.pulses += 1

    def tick(self, now: float) -> None:
        if self._low_since is not None:
            if now - self._low_since >= self.pulse_s:
                self._low_since = None
                self._write("1")
        elif self._last_pulse is None or now - self._last_pulse >= self.keepalive_s:
            self.pulse(now)

    def release(self) -> None:
        """Leave the line high (idle) on shutdown."""
        self._low_since = None
        self._write("1")

    def _write(self, value: str) -> bool:
        try:
            self.value_path.write_text(value + "\n")
            return True
        except OSError as e:
            self.write_errors += 1
            self.log(f"BRC GPIO {self.value_path}: cannot write {value}: {e}")
            return False
