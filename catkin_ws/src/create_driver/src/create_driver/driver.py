"""The Create 2 driver's logic without ROS: connect, stream, decode, drive, dock/undock, recover.

Below whatever commands it: forward motion stops while a cliff, wheel drop, bump or light bump is
seen (`safety`), impossible battery readings are dropped (`battery_sanity`), and a silent stream is
recovered step by step: stream re-requested, then the OI re-initialised (BRC pulsed if wired), then
the port reopened.

`CreateDriver` takes a function that opens a serial-like object (pyserial's `Serial` or anything
with read/write/in_waiting/close) so that the ROS node, the tests and the benchmark run the same
code. One thread calls `poll()` in a loop; any thread may call `set_velocity`/`dock`/`undock`.
"""
from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, List, Optional, Protocol, Sequence, Tuple

from create_driver import oi
from create_driver.battery_sanity import BatterySanity
from create_driver.brc import BrcLine
from create_driver.odometry import AXLE_LENGTH_M, EncoderOdometry, OdometryEstimate, twist_to_wheel_speeds
from create_driver.oi import ChargingState, OIMode
from create_driver.safety import SafetyStop, hazards_of
from mailbot_common.backoff import Backoff

# What the node publishes needs these; the stream of them is 64 bytes, 6 ms at 115200 baud.
DEFAULT_STREAM_IDS: Tuple[int, ...] = (7, 9, 10, 11, 12, 17, 21, 22, 23, 24, 25, 26, 34, 35, 43, 44, 45,
                                       46, 47, 48, 49, 50, 51, 58)
# The steps tried in turn while no frame comes, one per stream_timeout; a frame resets the ladder.
RECOVERY_STEPS = ("re-request stream", "re-initialise OI", "reopen port")


class SerialLike(Protocol):
    in_waiting: int

    def read(self, size: int = 1) -> bytes: ...

    def write(self, data: bytes) -> Optional[int]: ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class SensorState:
    """One stream frame in physical units."""
    stamp: float
    mode: OIMode
    bump_left: bool
    bump_right: bool
    wheeldrop_left: bool
    wheeldrop_right: bool
    cliffs: Tuple[bool, bool, bool, bool]   # left, front left, front right, right
    ir_omni: int
    charging_state: ChargingState
    voltage: float          # V
    current: float          # A, negative when discharging
    temperature: int        # degC
    charge: float           # Ah
    capacity: float         # Ah
    home_base: bool
    internal_charger: bool
    left_counts: int
    right_counts: int
    light_bumper: int       # bits, see oi.LIGHT_BUMPER_BITS
    stasis: int
    bumps_wheeldrops: int = 0                              # packet 7 as read
    light_signals: Tuple[int, ...] = (0, 0, 0, 0, 0, 0)    # packets 46-51, left to right
    charge_mah: int = 0                                    # packets 25, 26 as read
    capacity_mah: int = 0

    @property
    def charge_ratio(self) -> float:
        return self.charge / self.capacity if self.capacity > 0 else 0.0

    @classmethod
    def from_frame(cls, frame: oi.StreamFrame, stamp: float) -> "SensorState":
        v = frame.values
        bumps = v.get(7, 0)
        sources = v.get(34, 0)
        try:
            charging = ChargingState(v.get(21, 0))
        except ValueError:
            charging = ChargingState.FAULT
        try:
            mode = OIMode(v.get(35, 0))
        except ValueError:
            mode = OIMode.OFF
        return cls(
            stamp=stamp, mode=mode,
            bump_left=bool(bumps & oi.BUMP_LEFT), bump_right=bool(bumps & oi.BUMP_RIGHT),
            wheeldrop_left=bool(bumps & oi.WHEELDROP_LEFT), wheeldrop_right=bool(bumps & oi.WHEELDROP_RIGHT),
            cliffs=(bool(v.get(9, 0)), bool(v.get(10, 0)), bool(v.get(11, 0)), bool(v.get(12, 0))),
            ir_omni=v.get(17, 0), charging_state=charging,
            voltage=v.get(22, 0) / 1000.0, current=v.get(23, 0) / 1000.0, temperature=v.get(24, 0),
            charge=v.get(25, 0) / 1000.0, capacity=v.get(26, 0) / 1000.0,
            home_base=bool(sources & oi.SOURCE_HOME_BASE),
            internal_charger=bool(sources & oi.SOURCE_INTERNAL_CHARGER),
            left_counts=v.get(43, 0), right_counts=v.get(44, 0),
            light_bumper=v.get(45, 0), stasis=v.get(58, 0), bumps_wheeldrops=bumps,
            light_signals=tuple(v.get(pid, 0) for pid in range(46, 52)),
            charge_mah=v.get(25, 0), capacity_mah=v.get(26, 0))

    @property
    def lifted(self) -> bool:
        return self.wheeldrop_left or self.wheeldrop_right


@dataclass(frozen=True)
class DriverConfig:
    latch_cmd_duration: float = 0.2      # s without cmd_vel before the wheels are stopped
    stream_timeout: float = 1.0          # s without a frame before the stream is re-requested
    reconnect_min: float = 0.25          # s, first retry after the port is lost
    reconnect_max: float = 5.0           # s, the backoff doubles up to this
    stream_ids: Tuple[int, ...] = DEFAULT_STREAM_IDS
    undock_backoff_m: float = 0.25
    undock_speed: float = 0.1            # m/s backwards
    undock_turn_rad: float = math.pi / 2
    undock_turn_speed: float = 1.0       # rad/s
    undock_timeout: float = 10.0
    axle_m: float = AXLE_LENGTH_M
    light_bumper_stop_mask: int = 0x3F   # which light bumper bits (oi.LIGHT_BUMPER_BITS) stop forward motion
    brc_gpio: str = ""                   # sysfs value file of the GPIO wired to BRC; "" = not wired
    brc_keepalive: float = 60.0          # s between keep-awake pulses


@dataclass(frozen=True)
class DriverStatus:
    connected: bool
    frames_received: int
    frames_dropped: int
    checksum_errors: int
    malformed_frames: int
    dropped_bytes: int
    stream_rerequests: int
    oi_reinits: int
    port_reopens: int
    connects: int
    disconnects: int
    last_error: str
    seconds_since_frame: Optional[float]
    undocking: bool
    undocks_completed: int
    undocks_timed_out: int
    hazards: str                      # the active ones, "none" if none
    safety_counters: Tuple[Tuple[str, int], ...]
    battery_dropped: int
    battery_last_reason: str
    brc_pulses: int


@dataclass(frozen=True)
class DriverEvent:
    """Something the node reports beyond the sensor stream: `undocked` (done) or `undock_failed`."""
    kind: str
    text: str


@dataclass(frozen=True)
class Update:
    state: SensorState          # charge/capacity: the last believable reading, see battery_valid
    odom: OdometryEstimate
    battery_valid: bool = True  # False until a believable battery reading has been seen


@dataclass
class Leds:
    """What LEDs (139) sets: the four indicator LEDs and the power LED's colour and intensity."""
    debris: bool = False
    spot: bool = False
    dock: bool = False
    check: bool = False
    power_color: int = oi.POWER_GREEN
    power_intensity: int = 0

    def command(self) -> bytes:
        bits = ((oi.LED_DEBRIS if self.debris else 0) | (oi.LED_SPOT if self.spot else 0)
                | (oi.LED_DOCK if self.dock else 0) | (oi.LED_CHECK_ROBOT if self.check else 0))
        return oi.leds(bits, self.power_color, self.power_intensity)


def song_notes(notes: Sequence[int], durations_s: Sequence[float]) -> List[Tuple[int, int]]:
    """ca_msgs/DefineSong's notes and durations (s) as Song (140)'s (note, 1/64 s) pairs; OIError if bad."""
    if len(notes) != len(durations_s):
        raise oi.OIError(f"{len(notes)} notes but {len(durations_s)} durations")
    pairs = []
    for note, duration in zip(notes, durations_s):
        if not (math.isfinite(duration) and 0.0 <= duration <= 255 / 64):
            raise oi.OIError(f"note duration {duration} s outside 0..{255 / 64:.3f}")
        pairs.append((int(note) if 31 <= note <= 127 else 0, int(round(duration * 64))))
    return pairs


@dataclass
class _Undock:
    phase: str                       # "back" or "turn"
    started: float
    start_x: float = 0.0
    start_y: float = 0.0
    start_theta: float = 0.0
    origin_set: bool = False
    turned: float = 0.0              # rad turned so far, summed frame by frame (a wrapped
                                     # difference from the start never reaches pi: it jumps to -pi)


class CreateDriver:
    """See the module docstring. `poll()` returns the decoded frames as `Update`s."""

    def __init__(self, open_port: Callable[[], SerialLike], config: DriverConfig = DriverConfig(),
                 clock: Callable[[], float] = time.monotonic,
                 log: Callable[[str], None] = lambda msg: None) -> None:
        self.config = config
        self._open_port = open_port
        self._clock = clock
        self._log = log
        self._port: Optional[SerialLike] = None
        self._write_lock = threading.Lock()
        self._state_lock = threading.RLock()
        self.decoder = oi.StreamDecoder(config.stream_ids)
        self.odometry = EncoderOdometry(axle_m=config.axle_m)
        self._backoff = Backoff(config.reconnect_min, config.reconnect_max)
        self._next_attempt = 0.0
        self._last_frame: Optional[float] = None
        self._last_request = 0.0
        self._last_cmd: Optional[float] = None
        self._moving = False
        self._desired_mode = OIMode.FULL
        self._undock: Optional[_Undock] = None
        self.latest: Optional[Update] = None
        self.stream_rerequests = 0
        self.oi_reinits = 0
        self.port_reopens = 0
        self._ladder = 0                 # index into RECOVERY_STEPS of the next step to try
        self.safety = SafetyStop()
        self.battery = BatterySanity()
        self._battery_was_ok = True
        self.brc: Optional[BrcLine] = BrcLine(Path(config.brc_gpio), keepalive_s=config.brc_keepalive,
                                              log=log) if config.brc_gpio else None
        self._wheels = (0.0, 0.0)        # (left, right) mm/s last asked for, before the safety gate
        self._events: List[DriverEvent] = []
        self.leds = Leds()
        self._hazard_window = -math.inf   # start of the second whose hazard log lines are counted
        self._hazard_lines = 0
        self._hazard_log_skipped = 0
        self.undocks_completed = 0
        self.undocks_timed_out = 0
        self.connects = 0
        self.disconnects = 0
        self.last_error = ""
        self.sent: List[bytes] = []      # the last commands written, for diagnostics and tests
        self._closed = False
        self._write_error: Optional[str] = None

    # ------------------------------------------------------------ connection

    @property
    def connected(self) -> bool:
        return self._port is not None

    def _connect(self, now: float) -> None:
        try:
            port = self._open_port()
        except Exception as e:  # noqa: BLE001 - any failure to open is "not there yet"
            self._fail(f"cannot open port: {e}", now, was_connected=False)
            return
        self._port = port
        self.connects += 1
        self._backoff.reset()
        self.decoder.reset()
        self.odometry.reset(keep_pose=True)   # the robot's counters may have restarted meanwhile
        self._log(f"connected (attempt {self.connects})")
        self._ladder = 0
        self._init_oi(now)

    def _init_oi(self, now: float) -> None:
        """Start (Passive), the mode wanted, the stream: what a fresh or re-initialised OI needs."""
        mode_cmd = oi.full() if self._desired_mode == OIMode.FULL else b""
        self._send(oi.start() + mode_cmd + oi.stream(self.config.stream_ids) + self._leds_again())
        self._last_request = now

    def _leds_again(self) -> bytes:
        """The LEDs as last set, for an OI back in Full mode: in Passive (docked, or after Start) the
        Create ignores LEDs (139), so a colour set meanwhile was lost."""
        if self._desired_mode != OIMode.FULL or self.leds == Leds():
            return b""
        return self.leds.command()

    def _recover(self, now: float, silent_s: float) -> None:
        """One step of the ladder; the next one comes if another stream_timeout passes silent."""
        step = RECOVERY_STEPS[self._ladder]
        self._log(f"no stream frame for {silent_s:.1f} s; recovery step {self._ladder + 1}: {step}")
        self._ladder = min(self._ladder + 1, len(RECOVERY_STEPS) - 1)
        if step == "re-request stream":
            self.stream_rerequests += 1
            self._send(oi.stream(self.config.stream_ids))
            self._last_request = now
        elif step == "re-initialise OI":
            self.oi_reinits += 1
            if self.brc is not None:
                self.brc.pulse(now)      # a sleeping robot only hears BRC
            self._init_oi(now)
        else:
            self.port_reopens += 1
            self._fail("the OI does not answer; reopening the port", now)
            self._next_attempt = now     # at once: the port is there, only the link is stuck

    def _fail(self, error: str, now: float, was_connected: bool = True) -> None:
        if error != self.last_error or was_connected:
            self._log(error)
        self.last_error = error
        port, self._port = self._port, None
        if port is not None:
            self.disconnects += 1
            try:
                port.close()
            except Exception:  # noqa: BLE001 - it is gone already
                pass
        self._next_attempt = now + self._backoff.next_delay()
        self._moving = False

    def _send(self, data: bytes) -> bool:
        with self._write_lock:
            port = self._port
            if port is None:
                return False
            try:
                port.write(data)
            except Exception as e:  # noqa: BLE001 - a write error means the link is gone
                # handled by the polling thread: taking the state lock here could deadlock with it
                self._write_error = f"write failed: {e}"
                return False
            self.sent.append(data)
            del self.sent[:-50]
            return True

    # ------------------------------------------------------------ commands

    def set_velocity(self, linear_m_s: float, angular_rad_s: float) -> None:
        """cmd_vel: Drive Direct now; the wheels stop if no new one comes within the latch time.

        While a hazard is active the forward part is taken out first (see `safety`)."""
        with self._state_lock:
            if self._undock is not None:
                return                   # the undock maneuver owns the wheels until it ends
            left, right = twist_to_wheel_speeds(linear_m_s, angular_rad_s, self.config.axle_m)
            self._last_cmd = self._clock()
            self._wheels = (left, right)
            left, right = self.safety.gate(left, right)
            self._moving = left != 0.0 or right != 0.0
            # sent under the state lock: a command gated before a hazard was known cannot overtake
            # the stop that the poll thread sends when it learns of it
            self._send(oi.drive_direct(right, left))

    def _on_hazards(self, state: SensorState) -> None:
        """A frame's hazards: log what began or cleared, and stop forward motion at once if one began."""
        hazards = hazards_of(state.bumps_wheeldrops, state.cliffs, state.light_bumper,
                             self.config.light_bumper_stop_mask)
        change = self.safety.observe(hazards)
        if not change:
            return
        if change.began:
            self._log_hazard(f"safety stop: {', '.join(sorted(change.began))}; forward motion stopped "
                             f"(active: {self.safety.describe()})")
            left, right = self._wheels
            if self._moving and (left + right) > 0.0 and self._undock is None:
                left, right = self.safety.gate(left, right)
                self._moving = left != 0.0 or right != 0.0
                self._send(oi.drive_direct(right, left))
            if len(change.began) == len(self.safety.active):   # the first hazard of a stop
                # the "check robot" light tells people why it stopped; after the stop on the line,
                # it also marks from where on every command was gated
                self.leds = replace(self.leds, check=True)
                self._send(self.leds.command())
        if change.cleared:
            self._log_hazard(f"cleared: {', '.join(sorted(change.cleared))} (active: {self.safety.describe()})")
            if not self.safety.active:
                self.leds = replace(self.leds, check=False)
                self._send(self.leds.command())

    def _log_hazard(self, text: str) -> None:
        """A light bumper at its threshold can flicker at the stream's 66 Hz: at most 10 lines a second
        (every event is still counted)."""
        now = self._clock()
        if now - self._hazard_window >= 1.0:
            self._hazard_window, self._hazard_lines = now, 0
        if self._hazard_lines >= 10:
            self._hazard_log_skipped += 1
            return
        if self._hazard_log_skipped:
            text += f" ({self._hazard_log_skipped} changes not logged before this)"
        self._hazard_lines += 1
        self._hazard_log_skipped = 0
        self._log(text)

    def _check_battery(self, state: SensorState) -> Tuple[SensorState, bool]:
        """The state with the last believable charge and capacity in it, and whether there is one."""
        ok = self.battery.accept(state.charge_mah, state.capacity_mah, state.stamp)
        if not ok and self._battery_was_ok:
            self._log(f"battery reading dropped: {self.battery.last_reason} "
                      f"({self.battery.dropped} dropped so far)")
        self._battery_was_ok = ok
        good = self.battery.good
        if good is None:
            return state, False
        if not ok:
            state = replace(state, charge=good.charge_mah / 1000.0, capacity=good.capacity_mah / 1000.0,
                            charge_mah=good.charge_mah, capacity_mah=good.capacity_mah)
        return state, True

    def set_leds(self, **changes: object) -> None:
        """Change some of the LEDs (Leds' field names) and send the whole LEDs command."""
        with self._state_lock:
            self.leds = replace(self.leds, **changes)
            command = self.leds.command()
        self._send(command)

    def set_ascii(self, text: str) -> None:
        """The four-digit display; OIError for a character it cannot show."""
        self._send(oi.digit_leds_ascii(text))

    def define_song(self, number: int, notes: Sequence[int], durations_s: Sequence[float]) -> None:
        self._send(oi.song(number, song_notes(notes, durations_s)))

    def play_song(self, number: int) -> None:
        self._send(oi.play(number))

    def pop_events(self) -> List[DriverEvent]:
        with self._state_lock:
            events, self._events = self._events, []
            return events

    def dock(self) -> None:
        """Seek Dock: the robot drives itself onto the dock and charges there (Passive mode)."""
        with self._state_lock:
            self._undock = None
            self._moving = False
            self._desired_mode = OIMode.PASSIVE
        self._send(oi.seek_dock())

    def undock(self) -> None:
        """Back off the dock, turn away, and stay in Full mode."""
        with self._state_lock:
            self._desired_mode = OIMode.FULL
            self._moving = False
            self._undock = _Undock("back", self._clock())
        speed = self.config.undock_speed * 1000.0
        self._send(oi.full() + oi.drive_direct(-speed, -speed) + self._leds_again())

    def _advance_undock(self, now: float) -> None:
        u = self._undock
        if u is None:
            return
        pose = self.odometry.pose
        if not u.origin_set:
            u.start_x, u.start_y, u.start_theta, u.origin_set = pose.x, pose.y, pose.theta, True
        if now - u.started > self.config.undock_timeout:
            self._log("undock timed out; stopping")
            self.undocks_timed_out += 1
            self._events.append(DriverEvent("undock_failed", f"timed out in phase {u.phase}"))
            self._finish_undock()
            return
        if u.phase == "back":
            if math.hypot(pose.x - u.start_x, pose.y - u.start_y) >= self.config.undock_backoff_m:
                if self.config.undock_turn_rad <= 0.0:
                    self._finish_undock()
                    return
                u.phase = "turn"
                u.start_theta = pose.theta
                wheel = self.config.undock_turn_speed * self.config.axle_m / 2.0 * 1000.0
                self._send(oi.drive_direct(wheel, -wheel))
        elif u.phase == "turn":
            u.turned += abs(math.atan2(math.sin(pose.theta - u.start_theta), math.cos(pose.theta - u.start_theta)))
            u.start_theta = pose.theta
            if u.turned >= self.config.undock_turn_rad:
                self.undocks_completed += 1
                self._log(f"undocked: backed off {self.config.undock_backoff_m:.2f} m, turned {u.turned:.2f} rad")
                self._events.append(DriverEvent("undocked", f"turned {u.turned:.2f} rad"))
                self._finish_undock()

    def _finish_undock(self) -> None:
        self._undock = None
        self._send(oi.drive_direct(0, 0))

    # ------------------------------------------------------------ the loop

    def poll(self) -> List[Update]:
        """Read what has arrived (blocking at most the port's timeout) and run the timers."""
        if self._closed:
            return []
        now = self._clock()
        if self.brc is not None:
            self.brc.tick(now)
        if self._write_error is not None and self._port is not None:
            with self._state_lock:
                self._fail(self._write_error, now)
        self._write_error = None
        if self._port is None:
            with self._state_lock:
                if now >= self._next_attempt:
                    self._connect(now)
            if self._port is None:
                return []
        data = b""
        port = self._port
        try:
            data = port.read(max(1, port.in_waiting))
        except Exception as e:  # noqa: BLE001 - pyserial raises SerialException/OSError/TypeError
            with self._state_lock:
                if self._port is port:
                    self._fail(f"read failed: {e}", self._clock())
            return []
        now = self._clock()
        updates: List[Update] = []
        with self._state_lock:
            frames = self.decoder.feed(data) if data else []
            for i, frame in enumerate(frames):
                # frames that arrived together were sent 15 ms apart
                stamp = now - (len(frames) - 1 - i) * oi.STREAM_PERIOD_S
                state = SensorState.from_frame(frame, stamp)
                self._on_hazards(state)
                state, battery_valid = self._check_battery(state)
                odom = self.odometry.update(state.left_counts, state.right_counts, stamp)
                updates.append(Update(state, odom, battery_valid))
            if frames:
                self._last_frame = now
                self._ladder = 0
                self.latest = updates[-1]
            self._timers(now)
        return updates

    def _timers(self, now: float) -> None:
        if self._port is None:
            return
        if self._undock is not None:
            self._advance_undock(now)
        elif self._moving and self._last_cmd is not None and now - self._last_cmd > self.config.latch_cmd_duration:
            self._moving = False
            self._send(oi.drive_direct(0, 0))
        last_heard = max(self._last_frame or 0.0, self._last_request)
        if now - last_heard > self.config.stream_timeout:
            self._recover(now, now - max(self._last_frame or self._last_request, 0.0))

    def status(self) -> DriverStatus:
        with self._state_lock:
            s = self.decoder.stats
            return DriverStatus(
                connected=self._port is not None, frames_received=s.frames,
                frames_dropped=s.frames_dropped, checksum_errors=s.checksum_errors,
                malformed_frames=s.malformed_frames, dropped_bytes=s.dropped_bytes,
                stream_rerequests=self.stream_rerequests, oi_reinits=self.oi_reinits,
                port_reopens=self.port_reopens, connects=self.connects,
                disconnects=self.disconnects, last_error=self.last_error,
                seconds_since_frame=None if self._last_frame is None else self._clock() - self._last_frame,
                undocking=self._undock is not None, undocks_completed=self.undocks_completed,
                undocks_timed_out=self.undocks_timed_out, hazards=self.safety.describe(),
                safety_counters=tuple(self.safety.counters()), battery_dropped=self.battery.dropped,
                battery_last_reason=self.battery.last_reason,
                brc_pulses=0 if self.brc is None else self.brc.pulses)

    def close(self, stop_robot: bool = True) -> None:
        """Stop the wheels, leave the OI in Passive mode, close the port."""
        if stop_robot and self._port is not None:
            self._send(oi.drive_direct(0, 0) + oi.start())
        self._closed = True
        if self.brc is not None:
            self.brc.release()
        with self._state_lock:
            port, self._port = self._port, None
        if port is not None:
            try:
                port.close()
            except Exception:  # noqa: BLE001
                pass
