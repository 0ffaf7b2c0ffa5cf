"""The iRobot Create 2 Open Interface: opcodes, command encoding, sensor packets and the stream decoder.

Source: iRobot, "Create 2 Open Interface (OI) Specification based on the iRobot Roomba 600".
Pure Python (no serial, no rospy) so that the driver, the virtual robot and the tests share one
definition of the wire format.
"""
from __future__ import annotations

import enum
import functools
import struct
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

MAX_WHEEL_SPEED_MM_S = 500
MAX_RADIUS_MM = 2000
# Drive's special radii: straight, and turn in place (counter-clockwise / clockwise).
RADIUS_STRAIGHT = 32767
RADIUS_TURN_CCW = 1
RADIUS_TURN_CW = -1

STREAM_HEADER = 19
STREAM_PERIOD_S = 0.015


class Opcode(enum.IntEnum):
    RESET = 7
    START = 128
    BAUD = 129
    SAFE = 131
    FULL = 132
    POWER = 133
    SPOT = 134
    CLEAN = 135
    MAX = 136
    DRIVE = 137
    MOTORS = 138
    LEDS = 139
    SONG = 140
    PLAY = 141
    SENSORS = 142
    SEEK_DOCK = 143
    PWM_MOTORS = 144
    DRIVE_DIRECT = 145
    DRIVE_PWM = 146
    STREAM = 148
    QUERY_LIST = 149
    PAUSE_RESUME_STREAM = 150
    DIGIT_LEDS_ASCII = 164
    STOP = 173


class OIMode(enum.IntEnum):
    OFF = 0
    PASSIVE = 1
    SAFE = 2
    FULL = 3


class ChargingState(enum.IntEnum):
    NOT_CHARGING = 0
    RECONDITIONING = 1
    FULL_CHARGING = 2
    TRICKLE = 3
    WAITING = 4
    FAULT = 5


# Bits of packet 7 (bumps and wheel drops), 34 (charging sources), 45 (light bumper).
BUMP_RIGHT = 0x01
BUMP_LEFT = 0x02
WHEELDROP_RIGHT = 0x04
WHEELDROP_LEFT = 0x08
SOURCE_INTERNAL_CHARGER = 0x01
SOURCE_HOME_BASE = 0x02
LIGHT_BUMPER_BITS = ("left", "front_left", "center_left", "center_right", "front_right", "right")


@dataclass(frozen=True)
class PacketSpec:
    """One sensor packet: its id, payload size in bytes, signedness and unit."""
    id: int
    name: str
    size: int
    signed: bool = False
    unit: str = ""

    @property
    def minimum(self) -> int:
        return -(1 << (8 * self.size - 1)) if self.signed else 0

    @property
    def maximum(self) -> int:
        return (1 << (8 * self.size - 1)) - 1 if self.signed else (1 << (8 * self.size)) - 1


def _p(pid: int, name: str, size: int, signed: bool = False, unit: str = "") -> Tuple[int, PacketSpec]:
    return pid, PacketSpec(pid, name, size, signed, unit)


PACKETS: Dict[int, PacketSpec] = dict([
    _p(7, "bumps_wheeldrops", 1, unit="bits"),
    _p(8, "wall", 1, unit="bool"),
    _p(9, "cliff_left", 1, unit="bool"),
    _p(10, "cliff_front_left", 1, unit="bool"),
    _p(11, "cliff_front_right", 1, unit="bool"),
    _p(12, "cliff_right", 1, unit="bool"),
    _p(13, "virtual_wall", 1, unit="bool"),
    _p(14, "wheel_overcurrents", 1, unit="bits"),
    _p(15, "dirt_detect", 1),
    _p(16, "unused_16", 1),
    _p(17, "ir_omni", 1, unit="char"),
    _p(18, "buttons", 1, unit="bits"),
    _p(19, "distance", 2, True, "mm"),
    _p(20, "angle", 2, True, "deg"),
    _p(21, "charging_state", 1, unit="enum"),
    _p(22, "voltage", 2, unit="mV"),
    _p(23, "current", 2, True, "mA"),
    _p(24, "temperature", 1, True, "degC"),
    _p(25, "charge", 2, unit="mAh"),
    _p(26, "capacity", 2, unit="mAh"),
    _p(27, "wall_signal", 2),
    _p(28, "cliff_left_signal", 2),
    _p(29, "cliff_front_left_signal", 2),
    _p(30, "cliff_front_right_signal", 2),
    _p(31, "cliff_right_signal", 2),
    _p(32, "unused_32", 1),
    _p(33, "unused_33", 2),
    _p(34, "charging_sources", 1, unit="bits"),
    _p(35, "oi_mode", 1, unit="enum"),
    _p(36, "song_number", 1),
    _p(37, "song_playing", 1, unit="bool"),
    _p(38, "stream_packets", 1),
    _p(39, "requested_velocity", 2, True, "mm/s"),
    _p(40, "requested_radius", 2, True, "mm"),
    _p(41, "requested_right_velocity", 2, True, "mm/s"),
    _p(42, "requested_left_velocity", 2, True, "mm/s"),
    # The spec gives the encoder counts as 0..65535, rolling over: unsigned, the reader unwraps.
    _p(43, "left_encoder_counts", 2, unit="counts"),
    _p(44, "right_encoder_counts", 2, unit="counts"),
    _p(45, "light_bumper", 1, unit="bits"),
    _p(46, "light_bump_left_signal", 2),
    _p(47, "light_bump_front_left_signal", 2),
    _p(48, "light_bump_center_left_signal", 2),
    _p(49, "light_bump_center_right_signal", 2),
    _p(50, "light_bump_front_right_signal", 2),
    _p(51, "light_bump_right_signal", 2),
    _p(52, "ir_left", 1, unit="char"),
    _p(53, "ir_right", 1, unit="char"),
    _p(54, "left_motor_current", 2, True, "mA"),
    _p(55, "right_motor_current", 2, True, "mA"),
    _p(56, "main_brush_current", 2, True, "mA"),
    _p(57, "side_brush_current", 2, True, "mA"),
    _p(58, "stasis", 1, unit="bits"),
])

# Group packets: one id standing for a run of single packets, sent back to back.
GROUPS: Dict[int, Tuple[int, ...]] = {
    0: tuple(range(7, 27)),
    1: tuple(range(7, 17)),
    2: tuple(range(17, 21)),
    3: tuple(range(21, 27)),
    4: tuple(range(27, 35)),
    5: tuple(range(35, 43)),
    6: tuple(range(7, 43)),
    100: tuple(range(7, 59)),
    101: tuple(range(43, 59)),
    106: tuple(range(46, 52)),
    107: tuple(range(54, 59)),
}

PACKET_IDS_BY_NAME: Dict[str, int] = {spec.name: pid for pid, spec in PACKETS.items()}


class OIError(ValueError):
    """A value or packet the Open Interface cannot represent."""


def members(packet_id: int) -> Tuple[int, ...]:
    """The single packets a (possibly group) packet id stands for."""
    if packet_id in PACKETS:
        return (packet_id,)
    if packet_id in GROUPS:
        return GROUPS[packet_id]
    raise OIError(f"unknown sensor packet id {packet_id}")


def packet_size(packet_id: int) -> int:
    return sum(PACKETS[m].size for m in members(packet_id))


# ---------------------------------------------------------------- command encoding

def _int16(value: int) -> bytes:
    return struct.pack(">h", int(value))


def _clamp(value: float, limit: int) -> int:
    return int(max(-limit, min(limit, round(value))))


def start() -> bytes:
    return bytes([Opcode.START])


def reset() -> bytes:
    return bytes([Opcode.RESET])


def stop() -> bytes:
    return bytes([Opcode.STOP])


def safe() -> bytes:
    return bytes([Opcode.SAFE])


def full() -> bytes:
    return bytes([Opcode.FULL])


def seek_dock() -> bytes:
    return bytes([Opcode.SEEK_DOCK])


def drive(velocity_mm_s: float, radius_mm: int) -> bytes:
    """Drive (137): velocity ±500 mm/s, radius ±2000 mm or one of the special radii."""
    if radius_mm not in (RADIUS_STRAIGHT, -32768, RADIUS_TURN_CCW, RADIUS_TURN_CW):
        radius_mm = _clamp(radius_mm, MAX_RADIUS_MM)
    return bytes([Opcode.DRIVE]) + _int16(_clamp(velocity_mm_s, MAX_WHEEL_SPEED_MM_S)) + _int16(radius_mm)


def drive_direct(right_mm_s: float, left_mm_s: float) -> bytes:
    """Drive Direct (145): the right wheel's velocity first, as on the wire; each clamped to ±500."""
    return (bytes([Opcode.DRIVE_DIRECT]) + _int16(_clamp(right_mm_s, MAX_WHEEL_SPEED_MM_S))
            + _int16(_clamp(left_mm_s, MAX_WHEEL_SPEED_MM_S)))


def _ids(packet_ids: Sequence[int]) -> bytes:
    for pid in packet_ids:
        members(pid)
    if len(packet_ids) > 255:
        raise OIError("at most 255 packets per request")
    return bytes([len(packet_ids), *packet_ids])


def sensors(packet_id: int) -> bytes:
    members(packet_id)
    return bytes([Opcode.SENSORS, packet_id])


def query_list(packet_ids: Sequence[int]) -> bytes:
    return bytes([Opcode.QUERY_LIST]) + _ids(packet_ids)


def stream(packet_ids: Sequence[int]) -> bytes:
    return bytes([Opcode.STREAM]) + _ids(packet_ids)


def pause_resume_stream(resume: bool) -> bytes:
    return bytes([Opcode.PAUSE_RESUME_STREAM, 1 if resume else 0])


def leds(led_bits: int, power_color: int, power_intensity: int) -> bytes:
    for v in (led_bits, power_color, power_intensity):
        if not 0 <= v <= 255:
            raise OIError(f"LED argument {v} outside 0..255")
    return bytes([Opcode.LEDS, led_bits, power_color, power_intensity])


# Bits of LEDs (139)'s first data byte, and the power LED's colour byte (0 green .. 255 red).
LED_DEBRIS = 0x01
LED_SPOT = 0x02
LED_DOCK = 0x04
LED_CHECK_ROBOT = 0x08
POWER_GREEN = 0
POWER_RED = 255


def digit_leds_ascii(text: str) -> bytes:
    """Digit LEDs ASCII (164): four characters, 32..126, padded with spaces."""
    chars = (text + "    ")[:4]
    codes = [ord(c) for c in chars]
    for c in codes:
        if not 32 <= c <= 126:
            raise OIError(f"character {c} outside the display's 32..126")
    return bytes([Opcode.DIGIT_LEDS_ASCII, *codes])


def song(number: int, notes: Sequence[Tuple[int, int]]) -> bytes:
    """Song (140): song 0-4, up to 16 (MIDI note 31-127 or rest, duration in 1/64 s) pairs."""
    if not 0 <= number <= 4:
        raise OIError(f"song number {number} outside 0..4")
    if not 1 <= len(notes) <= 16:
        raise OIError(f"a song has 1..16 notes, not {len(notes)}")
    body = bytearray([Opcode.SONG, number, len(notes)])
    for note, duration in notes:
        if not 0 <= note <= 127 or not 0 <= duration <= 255:
            raise OIError(f"bad note ({note}, {duration})")
        body += bytes([note, duration])
    return bytes(body)


def play(number: int) -> bytes:
    if not 0 <= number <= 4:
        raise OIError(f"song number {number} outside 0..4")
    return bytes([Opcode.PLAY, number])


# Data bytes following each opcode; None = depends on the first data byte(s) (see command_length).
COMMAND_DATA_BYTES: Dict[int, Optional[int]] = {
    Opcode.RESET: 0, Opcode.START: 0, Opcode.BAUD: 1, Opcode.SAFE: 0, Opcode.FULL: 0,
    Opcode.POWER: 0, Opcode.SPOT: 0, Opcode.CLEAN: 0, Opcode.MAX: 0, Opcode.DRIVE: 4,
    Opcode.MOTORS: 1, Opcode.LEDS: 3, Opcode.SONG: None, Opcode.PLAY: 1, Opcode.SENSORS: 1,
    Opcode.SEEK_DOCK: 0, Opcode.PWM_MOTORS: 3, Opcode.DRIVE_DIRECT: 4, Opcode.DRIVE_PWM: 4,
    Opcode.STREAM: None, Opcode.QUERY_LIST: None, Opcode.PAUSE_RESUME_STREAM: 1,
    Opcode.DIGIT_LEDS_ASCII: 4, Opcode.STOP: 0,
}


def command_length(buf: bytes) -> Optional[int]:
    """Total length of the command at the start of buf; None if more bytes are needed to tell.

    Raises OIError for a byte that is no known opcode (the robot ignores it).
    """
    op = buf[0]
    if op not in COMMAND_DATA_BYTES:
        raise OIError(f"unknown opcode {op}")
    fixed = COMMAND_DATA_BYTES[op]
    if fixed is not None:
        return 1 + fixed
    if len(buf) < 2:
        return None
    if op == Opcode.SONG:
        if len(buf) < 3:
            return None
        return 3 + 2 * buf[2]
    return 2 + buf[1]


# ---------------------------------------------------------------- sensor packets

def encode_value(packet_id: int, value: int) -> bytes:
    spec = PACKETS.get(packet_id)
    if spec is None:
        raise OIError(f"unknown sensor packet id {packet_id}")
    value = int(value)
    if not spec.minimum <= value <= spec.maximum:
        raise OIError(f"packet {packet_id} ({spec.name}) value {value} outside "
                      f"{spec.minimum}..{spec.maximum}")
    return value.to_bytes(spec.size, "big", signed=spec.signed)


def decode_value(packet_id: int, data: bytes) -> int:
    spec = PACKETS[packet_id]
    if len(data) != spec.size:
        raise OIError(f"packet {packet_id} needs {spec.size} bytes, got {len(data)}")
    return int.from_bytes(data, "big", signed=spec.signed)


def encode_packet_data(packet_id: int, values: Mapping[int, int]) -> bytes:
    """Data bytes of a (group) packet, as Sensors/Query List return them (no id, no header)."""
    return b"".join(encode_value(m, values.get(m, 0)) for m in members(packet_id))


def decode_packet_data(packet_id: int, data: bytes) -> Dict[int, int]:
    out: Dict[int, int] = {}
    offset = 0
    for m in members(packet_id):
        size = PACKETS[m].size
        out[m] = decode_value(m, data[offset:offset + size])
        offset += size
    if offset != len(data):
        raise OIError(f"packet {packet_id} needs {offset} bytes, got {len(data)}")
    return out


def checksum(body: bytes) -> int:
    """The byte that makes the sum of the whole frame (header included) 0 modulo 256."""
    return (-sum(body)) & 0xFF


@dataclass(frozen=True)
class StreamLayout:
    """A stream payload's bytes for one list of packet ids as one struct: the ids and every value.

    The driver and the virtual Create exchange a frame every 15 ms (in lockstep trials, thousands a
    mission); one struct call a frame instead of a call per packet is most of the OI's cost."""
    packet_ids: Tuple[int, ...]
    single_ids: Tuple[int, ...]       # the values' packets, groups split, in payload order
    codec: struct.Struct
    id_slots: Tuple[int, ...]         # where in the struct's fields each packet id byte sits
    value_slots: Tuple[int, ...]      # and each value, in single_ids' order
    template: Tuple[int, ...] = ()    # the fields with the id bytes in place and every value 0

    @property
    def size(self) -> int:
        return self.codec.size

    def pack(self, values: Mapping[int, int]) -> bytes:
        row = list(self.template)
        for slot, m in zip(self.value_slots, self.single_ids):
            row[slot] = values.get(m, 0)
        return self.codec.pack(*row)

    def unpack(self, payload: bytes) -> Optional[Dict[int, int]]:
        """The values, or None when the payload is not this layout's (its size or its id bytes)."""
        if len(payload) != self.codec.size:
            return None
        row = self.codec.unpack(payload)
        if any(row[slot] != pid for slot, pid in zip(self.id_slots, self.packet_ids)):
            return None
        return {m: row[slot] for slot, m in zip(self.value_slots, self.single_ids)}


@functools.lru_cache(maxsize=64)
def stream_layout(packet_ids: Tuple[int, ...]) -> StreamLayout:
    fmt, singles, id_slots, value_slots = [">"], [], [], []
    for pid in packet_ids:
        id_slots.append(len(fmt) - 1)
        fmt.append("B")
        for m in members(pid):
            spec = PACKETS[m]
            value_slots.append(len(fmt) - 1)
            fmt.append({(1, False): "B", (1, True): "b", (2, False): "H", (2, True): "h"}[spec.size, spec.signed])
            singles.append(m)
    template = [0] * (len(id_slots) + len(value_slots))
    for slot, pid in zip(id_slots, packet_ids):
        template[slot] = pid
    return StreamLayout(tuple(packet_ids), tuple(singles), struct.Struct("".join(fmt)),
                        tuple(id_slots), tuple(value_slots), tuple(template))


def _stream_payload(packet_ids: Sequence[int], values: Mapping[int, int]) -> bytes:
    try:
        return stream_layout(tuple(packet_ids)).pack(values)
    except struct.error:
        # a value out of its packet's range (or not an integer): the packet by packet path says which
        return b"".join(bytes([pid]) + encode_packet_data(pid, values) for pid in packet_ids)


def encode_stream_frame(packet_ids: Sequence[int], values: Mapping[int, int]) -> bytes:
    """[19][n][id1][data1...][id2][data2...]...[checksum], n = bytes between n and checksum."""
    payload = _stream_payload(packet_ids, values)
    if len(payload) > 255:
        raise OIError(f"stream payload of {len(payload)} bytes does not fit in one frame")
    body = bytes([STREAM_HEADER, len(payload)]) + payload
    return body + bytes([checksum(body)])


def payload_length(packet_ids: Sequence[int]) -> int:
    return sum(1 + packet_size(pid) for pid in packet_ids)


# ---------------------------------------------------------------- stream decoder

@dataclass
class DecoderStats:
    frames: int = 0
    checksum_errors: int = 0
    malformed_frames: int = 0   # checksum right but the payload does not parse as requested
    dropped_bytes: int = 0      # bytes skipped while looking for a frame header

    @property
    def frames_dropped(self) -> int:
        return self.checksum_errors + self.malformed_frames


@dataclass(frozen=True)
class StreamFrame:
    """One decoded stream frame: single-packet id -> value (groups already split)."""
    values: Dict[int, int] = field(default_factory=dict)

    def __getitem__(self, packet_id: int) -> int:
        return self.values[packet_id]

    def get(self, packet_id: int, default: Optional[int] = None) -> Optional[int]:
        return self.values.get(packet_id, default)


class StreamDecoder:
    """Turns the byte stream of Stream (148) into frames, resynchronising on the 19 header.

    With `expected_ids` (the list the driver asked for) a frame is accepted only if it carries
    exactly those packets in that order, which makes a noise-born false frame all but impossible;
    without, any frame whose packets parse and whose checksum holds is accepted. On any failure the
    decoder moves on by ONE byte from the candidate header, so a real frame hidden behind a false
    header is still found.
    """

    def __init__(self, expected_ids: Optional[Sequence[int]] = None) -> None:
        self._buf = bytearray()
        self.stats = DecoderStats()
        self.expected_ids: Optional[Tuple[int, ...]] = None
        self._expected_n: Optional[int] = None
        self.set_expected(expected_ids)

    def set_expected(self, expected_ids: Optional[Sequence[int]]) -> None:
        if expected_ids is None:
            self.expected_ids, self._expected_n = None, None
        else:
            self.expected_ids = tuple(expected_ids)
            self._expected_n = payload_length(self.expected_ids)

    def reset(self) -> None:
        """Forget buffered bytes (after a reconnect); the counters stay."""
        self._buf.clear()

    @property
    def pending(self) -> int:
        return len(self._buf)

    def feed(self, data: bytes) -> List[StreamFrame]:
        self._buf += data
        frames: List[StreamFrame] = []
        buf = self._buf
        pos = 0
        while True:
            header = buf.find(STREAM_HEADER, pos)
            if header < 0:
                self.stats.dropped_bytes += len(buf) - pos
                pos = len(buf)
                break
            self.stats.dropped_bytes += header - pos
            pos = header
            if len(buf) - pos < 2:
                break
            n = buf[pos + 1]
            if self._expected_n is not None and n != self._expected_n:
                self.stats.dropped_bytes += 1
                pos += 1
                continue
            end = pos + n + 3
            if len(buf) < end:
                break
            if sum(buf[pos:end]) & 0xFF:
                self.stats.checksum_errors += 1
                self.stats.dropped_bytes += 1
                pos += 1
                continue
            frame = self._parse(bytes(buf[pos + 2:end - 1]))
            if frame is None:
                self.stats.malformed_frames += 1
                self.stats.dropped_bytes += 1
                pos += 1
                continue
            self.stats.frames += 1
            frames.append(frame)
            pos = end
        del buf[:pos]
        return frames

    def _parse(self, payload: bytes) -> Optional[StreamFrame]:
        if self.expected_ids is not None:
            values = stream_layout(self.expected_ids).unpack(payload)
            return None if values is None else StreamFrame(values)
        found: Dict[int, int] = {}
        offset = 0
        while offset < len(payload):
            pid = payload[offset]
            if pid not in PACKETS and pid not in GROUPS:
                return None
            size = packet_size(pid)
            data = payload[offset + 1:offset + 1 + size]
            if len(data) != size:
                return None
            found.update(decode_packet_data(pid, data))
            offset += 1 + size
        return StreamFrame(found)


def decode_stream(data: bytes, expected_ids: Optional[Sequence[int]] = None) -> List[StreamFrame]:
    """All complete frames in data (convenience for tests and tools)."""
    return StreamDecoder(expected_ids).feed(data)


def parse_commands(data: Iterable[int]) -> List[bytes]:
    """Split a byte sequence into whole commands; unknown bytes and a trailing partial are dropped."""
    buf = bytes(data)
    out: List[bytes] = []
    pos = 0
    while pos < len(buf):
        try:
            length = command_length(buf[pos:])
        except OIError:
            pos += 1
            continue
        if length is None or pos + length > len(buf):
            break
        out.append(buf[pos:pos + length])
        pos += length
    return out
