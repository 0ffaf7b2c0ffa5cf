"""Open Interface encoding/decoding: the spec's worked examples and hypothesis properties."""
import random

import pytest
from hypothesis import given, settings, strategies as st

from create_driver import oi

# ---------------------------------------------------------------- the spec's own examples


def test_drive_example_reverse_200_radius_500():
    # Spec, Drive: "drive in reverse at -200 mm/s while turning at a radius of 500 mm"
    assert oi.drive(-200, 500) == bytes([137, 255, 56, 1, 244])


def test_drive_direct_sends_right_wheel_first():
    assert oi.drive_direct(right_mm_s=-200, left_mm_s=500) == bytes([145, 255, 56, 1, 244])
    assert oi.drive_direct(right_mm_s=100, left_mm_s=0) == bytes([145, 0, 100, 0, 0])


def test_drive_direct_clamps_to_500():
    assert oi.drive_direct(900, -731) == bytes([145]) + (500).to_bytes(2, "big", signed=True) \
        + (-500).to_bytes(2, "big", signed=True)


def test_drive_keeps_special_radii_and_clamps_others():
    assert oi.drive(100, oi.RADIUS_STRAIGHT)[3:] == bytes([0x7F, 0xFF])
    assert oi.drive(100, oi.RADIUS_TURN_CW)[3:] == bytes([0xFF, 0xFF])
    assert oi.drive(100, 5000)[3:] == (2000).to_bytes(2, "big")


def test_stream_request_example():
    # Spec, Stream: left cliff signal (29) and virtual wall (13)
    assert oi.stream([29, 13]) == bytes([148, 2, 29, 13])
    assert oi.query_list([29, 13]) == bytes([149, 2, 29, 13])
    assert oi.pause_resume_stream(False) == bytes([150, 0])


def test_stream_frame_example_decodes():
    # Spec, Stream: 19 5 29 2 25 13 0 163 = cliff left signal 0x0219, no virtual wall
    frames = oi.decode_stream(bytes([19, 5, 29, 2, 25, 13, 0, 163]))
    assert len(frames) == 1
    assert frames[0].values == {29: 537, 13: 0}


def test_stream_frame_example_encodes():
    assert oi.encode_stream_frame([29, 13], {29: 537, 13: 0}) == bytes([19, 5, 29, 2, 25, 13, 0, 163])


def test_single_byte_commands():
    assert (oi.start(), oi.safe(), oi.full(), oi.seek_dock(), oi.stop(), oi.reset()) == \
        (b"\x80", b"\x83", b"\x84", b"\x8f", b"\xad", b"\x07")


def test_song_and_play_and_leds():
    assert oi.song(0, [(60, 32), (62, 16)]) == bytes([140, 0, 2, 60, 32, 62, 16])
    assert oi.play(0) == bytes([141, 0])
    assert oi.leds(4, 0, 128) == bytes([139, 4, 0, 128])
    with pytest.raises(oi.OIError):
        oi.song(5, [(60, 1)])


# ---------------------------------------------------------------- the packet table

@pytest.mark.parametrize("pid,size,signed,unit", [
    (7, 1, False, "bits"), (9, 1, False, "bool"), (12, 1, False, "bool"), (17, 1, False, "char"),
    (21, 1, False, "enum"), (22, 2, False, "mV"), (23, 2, True, "mA"), (24, 1, True, "degC"),
    (25, 2, False, "mAh"), (26, 2, False, "mAh"), (34, 1, False, "bits"), (35, 1, False, "enum"),
    (43, 2, False, "counts"), (44, 2, False, "counts"), (45, 1, False, "bits"), (58, 1, False, "bits"),
])
def test_packet_table(pid, size, signed, unit):
    spec = oi.PACKETS[pid]
    assert (spec.size, spec.signed, spec.unit) == (size, signed, unit)


def test_group_sizes_match_the_spec():
    # Spec, sensor quick reference: group sizes in bytes
    assert {g: oi.packet_size(g) for g in oi.GROUPS} == {
        0: 26, 1: 10, 2: 6, 3: 10, 4: 14, 5: 12, 6: 52, 100: 80, 101: 28, 106: 12, 107: 9}


def test_signed_current_and_temperature_decode():
    assert oi.decode_value(23, bytes([0xFF, 0x38])) == -200
    assert oi.decode_value(24, bytes([0xF6])) == -10
    assert oi.decode_value(43, bytes([0xFF, 0xFF])) == 65535
    assert oi.decode_value(22, bytes([0x3A, 0x98])) == 15000


def test_out_of_range_value_is_refused():
    with pytest.raises(oi.OIError, match="packet 24"):
        oi.encode_value(24, 200)
    with pytest.raises(oi.OIError):
        oi.encode_value(43, -1)
    with pytest.raises(oi.OIError, match="unknown"):
        oi.stream([99])


def test_command_parser_splits_variable_length_commands():
    data = oi.start() + oi.stream([7, 43, 44]) + bytes([200]) + oi.drive_direct(10, 20) \
        + oi.song(1, [(60, 8)]) + oi.full() + bytes([145, 0])
    assert oi.parse_commands(data) == [oi.start(), oi.stream([7, 43, 44]), oi.drive_direct(10, 20),
                                       oi.song(1, [(60, 8)]), oi.full()]


# ---------------------------------------------------------------- decoder behaviour

STREAM_IDS = [7, 21, 22, 23, 24, 25, 26, 35, 43, 44, 45]


def _values(rng):
    return {pid: rng.randint(oi.PACKETS[pid].minimum, oi.PACKETS[pid].maximum) for pid in STREAM_IDS}


def test_split_feeding_and_resync_after_garbage():
    rng = random.Random(1)
    vals = [_values(rng) for _ in range(3)]
    data = b"".join(oi.encode_stream_frame(STREAM_IDS, v) for v in vals)
    dec = oi.StreamDecoder(STREAM_IDS)
    got = []
    stream = b"\x13\x13\x00garbage" + data[:30] + b"\x13" + data[30:]
    # a stray header inside a frame costs that frame, not the ones after it
    for i in range(0, len(stream), 7):
        got += dec.feed(stream[i:i + 7])
    assert [f.values for f in got] == vals[1:]
    assert dec.stats.frames == 2
    assert dec.stats.dropped_bytes > 0


def test_checksum_error_is_counted_and_next_frame_survives():
    rng = random.Random(2)
    a, b = _values(rng), _values(rng)
    fa = bytearray(oi.encode_stream_frame(STREAM_IDS, a))
    fa[5] ^= 0x40
    dec = oi.StreamDecoder(STREAM_IDS)
    got = dec.feed(bytes(fa) + oi.encode_stream_frame(STREAM_IDS, b))
    assert [f.values for f in got] == [b]
    assert dec.stats.checksum_errors == 1
    assert dec.stats.frames_dropped == 1


def test_frame_with_other_packets_is_malformed_when_ids_expected():
    frame = oi.encode_stream_frame([29, 13], {29: 5, 13: 1})
    dec = oi.StreamDecoder([29, 8])
    assert dec.feed(frame) == []
    assert dec.stats.malformed_frames == 1


def test_group_packets_are_split_into_members():
    values = {pid: 1 for pid in oi.GROUPS[3]}
    values[23] = -1500
    [frame] = oi.decode_stream(oi.encode_stream_frame([3], values))
    assert frame[23] == -1500 and frame[26] == 1 and len(frame.values) == 6


# ---------------------------------------------------------------- properties

packet_ids = st.sampled_from(sorted(oi.PACKETS))


@st.composite
def packet_values(draw, ids=None):
    ids = draw(st.lists(packet_ids, min_size=1, max_size=12, unique=True)) if ids is None else ids
    return ids, {pid: draw(st.integers(oi.PACKETS[pid].minimum, oi.PACKETS[pid].maximum)) for pid in ids}


@given(packet_values())
def test_frame_round_trip(pv):
    ids, values = pv
    frame = oi.encode_stream_frame(ids, values)
    assert sum(frame) % 256 == 0
    [decoded] = oi.decode_stream(frame)
    assert decoded.values == values
    [decoded] = oi.decode_stream(frame, expected_ids=ids)
    assert decoded.values == values


@given(st.lists(st.sampled_from(sorted(oi.PACKETS) + sorted(oi.GROUPS)), min_size=1, max_size=6, unique=True),
       st.data())
def test_the_one_struct_frame_has_the_bytes_of_the_packet_by_packet_encoding(ids, data):
    singles = [m for pid in ids for m in oi.members(pid)]
    if len(set(singles)) != len(singles) or oi.payload_length(ids) > 255:
        return   # a packet twice (in two groups) or more than a frame holds: not a stream request
    values = {m: data.draw(st.integers(oi.PACKETS[m].minimum, oi.PACKETS[m].maximum)) for m in singles}
    by_packet = b"".join(bytes([pid]) + oi.encode_packet_data(pid, values) for pid in ids)
    frame = oi.encode_stream_frame(ids, values)
    assert frame[2:-1] == by_packet
    [decoded] = oi.decode_stream(frame, expected_ids=ids)
    assert decoded.values == values


def test_a_value_out_of_range_in_a_stream_frame_is_refused_naming_its_packet():
    with pytest.raises(oi.OIError, match=r"packet 21 \(charging_state\) value 300 outside 0..255"):
        oi.encode_stream_frame([7, 21], {7: 0, 21: 300})


@given(st.sampled_from(sorted(oi.PACKETS)), st.data())
def test_value_round_trip(pid, data):
    value = data.draw(st.integers(oi.PACKETS[pid].minimum, oi.PACKETS[pid].maximum))
    assert oi.decode_value(pid, oi.encode_value(pid, value)) == value


@given(st.floats(-2000, 2000), st.floats(-2000, 2000))
def test_drive_direct_round_trip(right, left):
    cmd = oi.drive_direct(right, left)
    assert oi.parse_commands(cmd) == [cmd]
    r = int.from_bytes(cmd[1:3], "big", signed=True)
    l = int.from_bytes(cmd[3:5], "big", signed=True)
    assert r == max(-500, min(500, round(right))) and l == max(-500, min(500, round(left)))


@settings(max_examples=300)
@given(st.lists(st.tuples(packet_values(STREAM_IDS), st.binary(max_size=40)), min_size=1, max_size=8),
       st.integers(1, 64))
def test_noise_between_frames_never_gives_a_wrong_frame(chunks, chunk_size):
    frames = [values for (_, values), _ in chunks]
    stream = b"".join(noise + oi.encode_stream_frame(STREAM_IDS, values) for (_, values), noise in chunks)
    dec = oi.StreamDecoder(STREAM_IDS)
    got = []
    for i in range(0, len(stream), chunk_size):
        got += [f.values for f in dec.feed(stream[i:i + chunk_size])]
    # every decoded frame is one of the sent ones, in order
    it = iter(frames)
    assert all(any(g == f for f in it) for g in got), "decoder produced a frame that was never sent"
    # and with the expected list, noise in between never hides a frame
    assert got == frames


@given(st.binary(max_size=600), st.integers(1, 50))
def test_pure_noise_never_raises(noise, chunk_size):
    for expected in (None, STREAM_IDS):
        dec = oi.StreamDecoder(expected)
        for i in range(0, len(noise), chunk_size):
            for frame in dec.feed(noise[i:i + chunk_size]):
                for pid, value in frame.values.items():
                    assert oi.PACKETS[pid].minimum <= value <= oi.PACKETS[pid].maximum
        assert dec.pending <= 258
