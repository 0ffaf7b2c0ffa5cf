"""A virtual iRobot Create 2: the robot's side of the serial line, on a pseudo-terminal.

It speaks the Open Interface to whatever opens `port` (the driver, unchanged), keeps the robot's
state (OI mode, wheels, encoders, battery, dock, bump), streams the requested packets every 15 ms,
and injects faults on demand. Time comes from whoever calls `step(dt)`: the built-in real-time
runner (`start()`), or a simulator with its own clock (`start(physics=False)` + its own `step`).
"""
from __future__ import annotations

import errno
import math
import os
import pty
import random
import select
import shutil
import tempfile
import threading
import time
import tty
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional, Sequence, Tuple

from create_driver import oi
from create_driver.odometry import AXLE_LENGTH_M, M_PER_COUNT, Pose2D, integrate
from create_driver.oi import ChargingState, OIMode, Opcode
from mailbot_common.polling import wait_for

DOCK_IR_CHAR = 172          # the dock's red + green buoys and force field, as packet 17 reports them
UNDOCK_DISTANCE_M = 0.05    # standalone: leaving the contacts by this much counts as off the dock


@dataclass
class BatteryModel:
    """How the battery drains and charges; the simulator may change any field at any time."""
    capacity_mah: float = 2696.0
    idle_draw_ma: float = 180.0
    motion_draw_ma_per_m_s: float = 1400.0   # extra draw per m/s of mean absolute wheel speed
    charge_ma: float = 1500.0
    trickle_ma: float = 60.0
    trickle_above_ratio: float = 0.97
    empty_mv: float = 13000.0
    full_mv: float = 16800.0
    temperature_c: int = 24


def scaled_battery(drain_factor: float = 1.0, charge_factor: float = 1.0,
                   capacity_mah: Optional[float] = None) -> BatteryModel:
    """The default battery with its draw and charge currents scaled (a quicker battery story)."""
    base = BatteryModel()
    return BatteryModel(capacity_mah=base.capacity_mah if capacity_mah is None else capacity_mah,
                        idle_draw_ma=base.idle_draw_ma * drain_factor,
                        motion_draw_ma_per_m_s=base.motion_draw_ma_per_m_s * drain_factor,
                        charge_ma=base.charge_ma * charge_factor, trickle_ma=base.trickle_ma * charge_factor)


@dataclass(frozen=True)
class ReceivedCommand:
    stamp: float     # time.monotonic() when parsed
    data: bytes      # the whole command, opcode first

    @property
    def opcode(self) -> int:
        return self.data[0]


class VirtualCreate:
    """One virtual Create 2 on a pty; `port` is a stable path that survives pull_link/restore_link."""

    def __init__(self, *, charge_ratio: float = 0.8, docked: bool = False,
                 battery: Optional[BatteryModel] = None, auto_dock_s: Optional[float] = 1.0,
                 pose: Pose2D = Pose2D(), link_dir: Optional[str] = None, seed: int = 0) -> None:
        self.battery = battery or BatteryModel()
        self._lock = threading.RLock()
        self._rng = random.Random(seed)
        self._own_dir = link_dir is None
        self._dir = Path(link_dir or tempfile.mkdtemp(prefix="virtual_create_"))
        self.port = str(self._dir / "create2")
        self.mode = OIMode.OFF
        self._requested = (0, 0)           # (left, right) mm/s as commanded
        self._requested_drive = (0, 0)     # Drive's (velocity, radius), for packets 39/40
        self._enc = [0.0, 0.0]             # float counts, reported modulo 2^16
        self._distance_mm = 0.0
        self._angle_deg = 0.0
        self._pose = pose
        self._charge_mah = self.battery.capacity_mah * charge_ratio
        self._docked = docked
        self._dock_pose = pose if docked else None
        self.auto_dock_s = auto_dock_s
        self._seek_elapsed: Optional[float] = None
        self.bump_left = False
        self.bump_right = False
        self.wheeldrop = False             # both wheels down: the robot lifted
        self.cliffs = [False, False, False, False]   # left, front left, front right, right
        self.ir_omni = 0
        self.light_bumper = 0
        self.light_signals = [0, 0, 0, 0, 0, 0]
        self.battery_override: Optional[Tuple[int, int]] = None   # (charge, capacity) mAh as sent
        self.asleep = False                # OI off until a BRC pulse (brc_path) or wake()
        self.brc_path: Optional[str] = None
        self._oi_hung = False              # stream stopped, stream requests ignored until Start
        self._wedged: List[int] = []       # fds of a wedged link, kept open; what arrives is dropped
        # Forward wheel commands executed while a cliff is seen and the driver shows its safety stop
        # (the "check robot" LED on): commands come in the order sent, so those are leaks.
        self.forward_commands_over_cliff = 0
        self._driver_stopping = False
        self._stream_ids: Tuple[int, ...] = ()
        self._stream_paused = False
        self._rx = bytearray()
        self._tx_noise = bytearray()
        self._corrupt_frames = 0
        self.commands: List[ReceivedCommand] = []
        self.frames_sent = 0
        self.stream_requests = 0
        self._master: Optional[int] = None
        self._slave: Optional[int] = None
        self._next_frame = 0.0
        self._thread: Optional[threading.Thread] = None
        self._running = False
        self._physics = True
        self._open_link()

    # ------------------------------------------------------------ the link

    def _open_link(self) -> None:
        master, slave = pty.openpty()
        # raw on both ends before anyone opens the slave: no echo, no CR/LF translation
        tty.setraw(master)
        tty.setraw(slave)
        os.set_blocking(master, False)
        tmp = self.port + ".new"
        if os.path.lexists(tmp):
            os.unlink(tmp)
        os.symlink(os.ttyname(slave), tmp)
        os.replace(tmp, self.port)
        self._master, self._slave = master, slave

    def _close_link(self) -> None:
        for fd in (self._master, self._slave, *self._wedged):
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass
        self._master = self._slave = None
        self._wedged = []
        if os.path.lexists(self.port):
            os.unlink(self.port)

    @property
    def link_up(self) -> bool:
        return self._master is not None

    @property
    def tty_name(self) -> Optional[str]:
        """The /dev/pts/N behind `port` now (it changes across pull_link/restore_link)."""
        return os.ttyname(self._slave) if self._slave is not None else None

    # ------------------------------------------------------------ state, for the simulator and tests

    @property
    def wheel_speeds(self) -> Tuple[float, float]:
        """(left, right) in m/s the wheels actually turn at (zero unless in Safe or Full mode)."""
        with self._lock:
            return self._actual_mm_s()[0] / 1000.0, self._actual_mm_s()[1] / 1000.0

    @property
    def requested_wheel_speeds(self) -> Tuple[int, int]:
        """(left, right) in mm/s as last commanded by Drive / Drive Direct."""
        return self._requested

    @property
    def pose(self) -> Pose2D:
        return self._pose

    def set_pose(self, pose: Pose2D) -> None:
        with self._lock:
            self._pose = pose

    @property
    def encoder_counts(self) -> Tuple[int, int]:
        with self._lock:
            return (int(math.floor(self._enc[0])) % 65536, int(math.floor(self._enc[1])) % 65536)

    @property
    def battery_charge(self) -> float:
        """mAh."""
        return self._charge_mah

    @property
    def battery_capacity(self) -> float:
        return self.battery.capacity_mah

    @property
    def charge_ratio(self) -> float:
        return self._charge_mah / self.battery.capacity_mah

    def set_charge_ratio(self, ratio: float) -> None:
        with self._lock:
            self._charge_mah = max(0.0, min(1.0, ratio)) * self.battery.capacity_mah

    @property
    def docked(self) -> bool:
        return self._docked

    @property
    def seeking_dock(self) -> bool:
        """True between Seek Dock and reaching the dock: the simulator may drive it there."""
        return self._seek_elapsed is not None

    def set_docked(self, docked: bool) -> None:
        """On the charging contacts or not (the simulator decides; standalone, auto_dock_s does)."""
        with self._lock:
            self._docked = docked
            self._dock_pose = self._pose if docked else None
            if docked:
                self._seek_elapsed = None
                if self.mode == OIMode.SAFE:   # powered charger: Safe mode falls back to Passive
                    self.mode = OIMode.PASSIVE
                    self._requested = (0, 0)

    def set_bump(self, left: bool = False, right: bool = False) -> None:
        with self._lock:
            self.bump_left, self.bump_right = left, right

    def set_cliff(self, left: bool = False, front_left: bool = False, front_right: bool = False,
                  right: bool = False) -> None:
        with self._lock:
            self.cliffs = [left, front_left, front_right, right]

    def set_hazard_sensors(self, bump_left: bool, bump_right: bool, light_bits: int,
                           light_signals: Sequence[int], cliffs: Sequence[bool], lifted: bool) -> None:
        """Everything a simulator's world puts under and before the robot, at once."""
        with self._lock:
            self.bump_left, self.bump_right = bump_left, bump_right
            self.light_bumper = light_bits
            self.light_signals = list(light_signals)
            self.cliffs = list(cliffs)
            self.wheeldrop = lifted

    def set_lifted(self, lifted: bool) -> None:
        """Both wheel drops (the robot picked up) and, as on the real robot, all four cliffs."""
        with self._lock:
            self.wheeldrop = lifted
            self.cliffs = [lifted] * 4

    @property
    def charging_state(self) -> ChargingState:
        with self._lock:
            return self._charging_state()

    @property
    def current_ma(self) -> float:
        with self._lock:
            return self._current_ma()

    @property
    def stream_ids(self) -> Tuple[int, ...]:
        return self._stream_ids

    def commands_with(self, opcode: int, since: int = 0) -> List[ReceivedCommand]:
        with self._lock:
            return [c for c in self.commands[since:] if c.opcode == opcode]

    # ------------------------------------------------------------ faults

    def inject_noise(self, data: "bytes | int") -> None:
        """Random bytes (or these bytes) on the line before the next frame."""
        with self._lock:
            if isinstance(data, int):
                data = bytes(self._rng.randrange(256) for _ in range(data))
            self._tx_noise += data

    def corrupt_frames(self, count: int) -> None:
        """The next `count` frames go out with one payload byte flipped (checksum errors)."""
        with self._lock:
            self._corrupt_frames += count

    def stall_stream(self) -> None:
        """The robot forgets its stream request (as after a brown-out): silence until re-requested."""
        with self._lock:
            self._stream_ids = ()

    def hang_oi(self) -> None:
        """The OI stops streaming and ignores stream requests until it is started again (Start, 128).

        What Create 2 users see after long charging: a fresh Stream request alone does not help."""
        with self._lock:
            self._oi_hung = True
            self._stream_ids = ()

    def sleep(self) -> None:
        """The robot falls asleep: silent and deaf until BRC is pulsed low (or wake())."""
        with self._lock:
            self.asleep = True
            self.mode = OIMode.OFF
            self._stream_ids = ()
            self._stop_wheels()

    def wake(self) -> None:
        with self._lock:
            self.asleep = False

    def wedge_link(self) -> None:
        """The serial adapter wedges: the open line stays open but dead; reopening the port helps."""
        with self._lock:
            if self._master is not None:
                self._wedged += [self._master, self._slave]
                self._master = self._slave = None
            self._rx.clear()
            self._open_link()

    def pull_link(self) -> None:
        """The USB cable is pulled: the pty goes away and `port` vanishes."""
        with self._lock:
            self._close_link()
            self._rx.clear()

    def restore_link(self) -> None:
        """Plugged back in: a new pty behind the same `port`; the robot's state is kept."""
        with self._lock:
            if self._master is None:
                self._open_link()

    # ------------------------------------------------------------ physics

    def _actual_mm_s(self) -> Tuple[int, int]:
        if self.mode in (OIMode.SAFE, OIMode.FULL) and not self.wheeldrop:
            return self._requested          # lifted, the wheels spin but move nothing
        return (0, 0)

    def _charging_state(self) -> ChargingState:
        if not (self._docked and self.mode == OIMode.PASSIVE):
            return ChargingState.NOT_CHARGING
        if self.charge_ratio >= self.battery.trickle_above_ratio:
            return ChargingState.TRICKLE
        return ChargingState.FULL_CHARGING

    def _current_ma(self) -> float:
        state = self._charging_state()
        if state == ChargingState.FULL_CHARGING:
            return self.battery.charge_ma
        if state == ChargingState.TRICKLE:
            return self.battery.trickle_ma
        left, right = self._actual_mm_s()
        mean_speed = (abs(left) + abs(right)) / 2000.0
        return -(self.battery.idle_draw_ma + self.battery.motion_draw_ma_per_m_s * mean_speed)

    def step(self, dt: float) -> None:
        """Advance the robot by dt seconds: wheels into encoders and pose, battery, docking."""
        if dt <= 0.0:
            return
        with self._lock:
            left, right = self._actual_mm_s()
            d_left, d_right = left / 1000.0 * dt, right / 1000.0 * dt
            self._enc[0] += d_left / M_PER_COUNT
            self._enc[1] += d_right / M_PER_COUNT
            self._distance_mm += (d_left + d_right) / 2.0 * 1000.0
            self._angle_deg += math.degrees((d_right - d_left) / AXLE_LENGTH_M)
            self._pose = integrate(self._pose, d_left, d_right)
            if self.mode != OIMode.OFF:
                charge = self._charge_mah + self._current_ma() * dt / 3600.0
                self._charge_mah = max(0.0, min(self.battery.capacity_mah, charge))
            if self._seek_elapsed is not None:
                self._seek_elapsed += dt
                if self.auto_dock_s is not None and self._seek_elapsed >= self.auto_dock_s:
                    self.set_docked(True)
            if self._docked and self._dock_pose is not None and self.auto_dock_s is not None:
                if math.hypot(self._pose.x - self._dock_pose.x,
                              self._pose.y - self._dock_pose.y) > UNDOCK_DISTANCE_M:
                    self._docked = False
                    self._dock_pose = None
            if self._docked and self.mode == OIMode.SAFE:
                self.set_docked(True)
            if self.mode == OIMode.SAFE and (self.wheeldrop or any(self.cliffs)):
                self.mode = OIMode.PASSIVE      # Safe mode's own stop; Full mode has none
                self._stop_wheels()

    # ------------------------------------------------------------ sensor values

    def sensor_values(self) -> dict:
        """Every single packet's current value (what Sensors / Query List / Stream would send)."""
        with self._lock:
            b = self.battery
            values = {pid: 0 for pid in oi.PACKETS}
            values[7] = ((oi.BUMP_LEFT if self.bump_left else 0) | (oi.BUMP_RIGHT if self.bump_right else 0)
                         | ((oi.WHEELDROP_LEFT | oi.WHEELDROP_RIGHT) if self.wheeldrop else 0))
            for pid, cliff in zip((9, 10, 11, 12), self.cliffs):
                values[pid] = int(cliff)
            values[17] = self.ir_omni or (DOCK_IR_CHAR if self._docked or self.seeking_dock else 0)
            values[19] = _clip16(round(self._distance_mm))
            values[20] = _clip16(round(self._angle_deg))
            values[21] = int(self._charging_state())
            ratio = self.charge_ratio
            values[22] = int(round(b.empty_mv + (b.full_mv - b.empty_mv) * ratio))
            values[23] = _clip16(round(self._current_ma()))
            values[24] = int(b.temperature_c)
            values[25] = int(round(self._charge_mah))
            values[26] = int(round(b.capacity_mah))
            values[34] = oi.SOURCE_HOME_BASE if self._docked else 0
            values[35] = int(self.mode)
            values[38] = len(self._stream_ids)
            values[39], values[40] = self._requested_drive
            values[41], values[42] = self._requested[1], self._requested[0]
            values[43], values[44] = self.encoder_counts
            values[45] = self.light_bumper & 0x3F
            for pid, signal in zip(range(46, 52), self.light_signals):
                values[pid] = max(0, min(4095, int(signal)))
            if self.battery_override is not None:
                values[25], values[26] = self.battery_override
            return values

    # ------------------------------------------------------------ the serial side

    def service(self, now: Optional[float] = None) -> None:
        """Read and act on pending commands; send a stream frame if one is due. Never blocks."""
        now = time.monotonic() if now is None else now
        with self._lock:
            self._check_brc()
            self._read_commands()
            if now >= self._next_frame:
                self._next_frame = max(self._next_frame + oi.STREAM_PERIOD_S, now)
                self._send_frame()

    def _check_brc(self) -> None:
        if not self.asleep or self.brc_path is None:
            return
        try:
            low = Path(self.brc_path).read_text().strip() == "0"
        except OSError:
            return
        if low:
            self.asleep = False

    def _read_commands(self) -> None:
        for fd in self._wedged[::2]:           # a wedged line swallows what the driver writes
            try:
                os.read(fd, 4096)
            except OSError:
                pass
        self._receive()
        pos = 0
        while pos < len(self._rx):
            try:
                length = oi.command_length(bytes(self._rx[pos:pos + 3]))
            except oi.OIError:
                pos += 1                       # the real OI ignores bytes that are no opcode
                continue
            if length is None or pos + length > len(self._rx):
                break
            self.execute(bytes(self._rx[pos:pos + length]))
            pos += length
        del self._rx[:pos]

    def _receive(self) -> None:
        """Append what has arrived on the line to _rx."""
        if self._master is None:
            return
        while True:
            try:
                chunk = os.read(self._master, 4096)
            except BlockingIOError:
                break
            except OSError as e:
                if e.errno == errno.EIO:       # nobody on the other end right now
                    break
                raise
            if not chunk:
                break
            self._rx += chunk

    def execute(self, cmd: bytes) -> None:
        """Act on one whole OI command as if it had come over the line."""
        with self._lock:
            self._execute(cmd)

    def _execute(self, cmd: bytes) -> None:
        if self.asleep:
            return                             # asleep, the OI hears nothing
        self.commands.append(ReceivedCommand(time.monotonic(), cmd))
        op = cmd[0]
        if op == Opcode.START:
            self.mode = OIMode.PASSIVE
            self._oi_hung = False
            self._stop_wheels()
        elif op in (Opcode.STOP, Opcode.RESET):
            self.mode = OIMode.OFF
            self._stream_ids = ()
            self._seek_elapsed = None
            self._stop_wheels()
        elif op in (Opcode.SAFE, Opcode.FULL):
            if self.mode != OIMode.OFF:
                self.mode = OIMode.SAFE if op == Opcode.SAFE else OIMode.FULL
                self._seek_elapsed = None
                if self._docked and self.mode == OIMode.SAFE:
                    self.set_docked(True)
        elif op == Opcode.DRIVE_DIRECT:
            if self.mode in (OIMode.SAFE, OIMode.FULL):
                right = int.from_bytes(cmd[1:3], "big", signed=True)
                left = int.from_bytes(cmd[3:5], "big", signed=True)
                if left + right > 0 and self._driver_stopping and any(self.cliffs):
                    self.forward_commands_over_cliff += 1
                self._requested = (_clip500(left), _clip500(right))
                self._requested_drive = (0, 0)
        elif op == Opcode.DRIVE:
            if self.mode in (OIMode.SAFE, OIMode.FULL):
                velocity = _clip500(int.from_bytes(cmd[1:3], "big", signed=True))
                radius = int.from_bytes(cmd[3:5], "big", signed=True)
                self._requested = _drive_to_wheels(velocity, radius)
                self._requested_drive = (velocity, radius)
        elif op == Opcode.LEDS:
            self._driver_stopping = bool(cmd[1] & oi.LED_CHECK_ROBOT)
        elif op == Opcode.SEEK_DOCK:
            if self.mode != OIMode.OFF:
                self.mode = OIMode.PASSIVE
                self._stop_wheels()
                if not self._docked:
                    self._seek_elapsed = 0.0
        elif op == Opcode.STREAM:
            ids = tuple(cmd[2:])
            if self._valid_ids(ids) and not self._oi_hung:
                self.stream_requests += 1
                self._stream_ids = ids
                self._stream_paused = False
        elif op == Opcode.PAUSE_RESUME_STREAM:
            self._stream_paused = cmd[1] == 0
        elif op == Opcode.SENSORS:
            if self._valid_ids(cmd[1:2]):
                self._write(oi.encode_packet_data(cmd[1], self.sensor_values()))
        elif op == Opcode.QUERY_LIST:
            ids = tuple(cmd[2:])
            if self._valid_ids(ids):
                values = self.sensor_values()
                self._write(b"".join(oi.encode_packet_data(pid, values) for pid in ids))

    @staticmethod
    def _valid_ids(ids: Sequence[int]) -> bool:
        return all(pid in oi.PACKETS or pid in oi.GROUPS for pid in ids)

    def _stop_wheels(self) -> None:
        self._requested = (0, 0)
        self._requested_drive = (0, 0)

    def _send_frame(self) -> None:
        if self._tx_noise:
            self._write(bytes(self._tx_noise))
            self._tx_noise.clear()
        if not self._stream_ids or self._stream_paused or self.mode == OIMode.OFF:
            return
        frame = bytearray(oi.encode_stream_frame(self._stream_ids, self.sensor_values()))

        # distance and angle are "since last read": a frame that carried them read them
        if 19 in self._stream_ids or 2 in self._stream_ids:
            self._distance_mm = 0.0
        if 20 in self._stream_ids or 2 in self._stream_ids:
            self._angle_deg = 0.0
        if self._corrupt_frames > 0:
            self._corrupt_frames -= 1
            frame[2 + self._rng.randrange(len(frame) - 3)] ^= 1 << self._rng.randrange(8)
        if self._write(bytes(frame)):
            self.frames_sent += 1

    def _write(self, data: bytes) -> bool:
        if self._master is None:
            return False
        try:
            os.write(self._master, data)
            return True
        except (BlockingIOError, OSError):
            return False                   # nobody reading and the pty buffer full: the bytes are lost

    # ------------------------------------------------------------ real-time runner

    def start(self, physics: bool = True) -> "VirtualCreate":
        """Run I/O (and, if physics, step(dt) by the wall clock) on a background thread."""
        if self._thread is not None:
            return self
        self._physics = physics
        self._running = True
        self._thread = threading.Thread(target=self._run, name="virtual_create", daemon=True)
        self._thread.start()
        return self

    def _run(self) -> None:
        last = time.monotonic()
        while self._running:
            timeout = max(0.0, self._next_frame - time.monotonic())
            master = self._master
            if master is not None:
                try:
                    select.select([master], [], [], timeout)
                except (OSError, ValueError):
                    time.sleep(timeout)
            else:
                time.sleep(timeout)
            now = time.monotonic()
            if self._physics:
                self.step(now - last)
            last = now
            try:
                self.service(now)
            except OSError:
                time.sleep(oi.STREAM_PERIOD_S)

    def stop(self) -> None:
        self._running = False
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None

    def close(self) -> None:
        self.stop()
        with self._lock:
            self._close_link()
        if self._own_dir:
            shutil.rmtree(self._dir, ignore_errors=True)

    def __enter__(self) -> "VirtualCreate":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def wait_until(self, predicate: Callable[["VirtualCreate"], bool], timeout: float = 5.0) -> bool:
        return wait_for(lambda: predicate(self), timeout, period=0.005)


class LoopbackCreate(VirtualCreate):
    """The virtual Create 2 with its serial line in memory instead of on a pty, for one thread.

    For lockstep runs in one process: bytes written on a pty reach the other end when the kernel's
    tty layer gets round to it, so what a read finds depends on scheduling; here a write is readable
    at once and a run is the same every time. `serial()` opens the host's end (what the driver's
    `open_port` returns); `pull_link` makes that end fail as a pulled cable does, until it is
    opened again after `restore_link`. Not thread-safe: the caller steps, services and polls in turn.
    """

    def __init__(self, **kwargs) -> None:
        self._to_robot = bytearray()
        self._to_host = bytearray()
        self._up = False
        self._generation = 0
        super().__init__(link_dir=_LOOPBACK_DIR, **kwargs)
        self.port = "loopback"

    def _open_link(self) -> None:
        self._up = True
        self._generation += 1
        self._to_robot.clear()
        self._to_host.clear()

    def _close_link(self) -> None:
        self._up = False
        self._to_robot.clear()
        self._to_host.clear()

    @property
    def link_up(self) -> bool:
        return self._up

    @property
    def tty_name(self) -> Optional[str]:
        return None

    def _receive(self) -> None:
        if self._up and self._to_robot:
            self._rx += self._to_robot
            self._to_robot.clear()

    def _write(self, data: bytes) -> bool:
        if not self._up:
            return False
        self._to_host += data
        return True

    def serial(self) -> "_LoopbackEnd":
        """The host's end of the line; OSError while the cable is pulled."""
        if not self._up:
            raise OSError(errno.ENOENT, "no such device (the loopback cable is pulled)", self.port)
        return _LoopbackEnd(self, self._generation)


_LOOPBACK_DIR = "/nonexistent/loopback"   # never created: LoopbackCreate has no pty to link


class _LoopbackEnd:
    """A pyserial-like end of a LoopbackCreate's line (read never blocks)."""

    def __init__(self, robot: LoopbackCreate, generation: int) -> None:
        self._robot = robot
        self._generation = generation
        self._closed = False

    def _check(self) -> None:
        r = self._robot
        if self._closed or not r._up or r._generation != self._generation:
            raise OSError(errno.EIO, "input/output error (the loopback cable was pulled)")

    @property
    def in_waiting(self) -> int:
        self._check()
        return len(self._robot._to_host)

    def read(self, size: int = 1) -> bytes:
        self._check()
        buf = self._robot._to_host
        data = bytes(buf[:size])
        del buf[:size]
        return data

    def write(self, data: bytes) -> int:
        self._check()
        self._robot._to_robot += data
        return len(data)

    def close(self) -> None:
        self._closed = True


def _clip16(value: int) -> int:
    return max(-32768, min(32767, int(value)))


def _clip500(value: int) -> int:
    return max(-oi.MAX_WHEEL_SPEED_MM_S, min(oi.MAX_WHEEL_SPEED_MM_S, int(value)))


def _drive_to_wheels(velocity: int, radius: int) -> Tuple[int, int]:
    """Drive (137)'s velocity and radius as (left, right) wheel speeds in mm/s."""
    if radius in (oi.RADIUS_STRAIGHT, -32768) or radius == 0:
        return velocity, velocity
    if radius == oi.RADIUS_TURN_CCW:
        return -velocity, velocity
    if radius == oi.RADIUS_TURN_CW:
        return velocity, -velocity
    half = AXLE_LENGTH_M * 500.0
    return (int(round(velocity * (radius - half) / radius)), int(round(velocity * (radius + half) / radius)))
