"""Bytes from outside our own virtual Create: the worked examples of iRobot's Open Interface spec.

Source: iRobot, "Create 2 Open Interface (OI) Specification based on the iRobot Roomba 600",
section Stream (148) and the command sections' examples. The example texts were read as quoted,
word for word, in the comments of public driver sources (found by searching public code for the
byte sequences); a copy of the Roomba 600 spec PDF is kept in github.com/MomsFriendlyRobotCompany/
pycreate2 (docs/iRobot/). No public capture of a real Create 2's stream was found: the driver
projects' tests (AutonomyLab/libcreate, pycreate2) use no bytes or random ones. So the spec's
example stream, the one sensor byte sequence iRobot published, is what is decoded here.

The spec's Stream (148) example says the robot sends `19 5 29 2 25 13 0 163` for packets 29 (left
cliff signal) and 13 (virtual wall), and that the signal "was 549 (0x0225)". The decimal bytes and
the checksum the spec gives (they sum to 256) make the signal 2 * 256 + 25 = 537: the spec wrote
the hex byte 0x25 as "25". The bytes, with their valid checksum, are taken as the truth here.
"""
import os
import pty
import tty

import serial

from create_driver import oi

SPEC_STREAM = bytes([19, 5, 29, 2, 25, 13, 0, 163])


def test_the_spec_stream_example_decodes_and_its_checksum_holds():
    assert sum(SPEC_STREAM) & 0xFF == 0
    frames = oi.decode_stream(SPEC_STREAM, expected_ids=[29, 13])
    assert [f.values for f in frames] == [{29: 537, 13: 0}]


def test_the_spec_stream_example_over_a_serial_line_amid_noise():
    master, slave = pty.openpty()
    tty.setraw(master)
    tty.setraw(slave)
    port = serial.Serial(os.ttyname(slave), 115200, timeout=0.2)
    try:
        # a reader joins a stream mid-frame: the tail of one frame, then three whole ones
        os.write(master, SPEC_STREAM[3:] + SPEC_STREAM * 3)
        decoder = oi.StreamDecoder([29, 13])
        frames = []
        data = b""
        while len(data) < 5 + 3 * len(SPEC_STREAM):
            chunk = port.read(64)
            assert chunk, "the bytes did not come through"
            data += chunk
        frames = decoder.feed(data)
        assert [f[29] for f in frames] == [537] * 3 and all(f[13] == 0 for f in frames)
        assert decoder.stats.dropped_bytes == 5 and decoder.stats.checksum_errors == 0
    finally:
        port.close()
        os.close(master)
        os.close(slave)


def test_our_commands_are_the_spec_examples_bytes():
    # Stream: "[148] [2] [29] [13]" asks for the example above
    assert oi.stream([29, 13]) == bytes([148, 2, 29, 13])
    # Drive: "in reverse at a velocity of -200 mm/s while turning at a radius of 500mm"
    assert oi.drive(-200, 500) == bytes([137, 255, 56, 1, 244])
    # Query List: "the state of the bumpers and the virtual wall sensor"
    assert oi.query_list([7, 13]) == bytes([149, 2, 7, 13])
    # LEDs: "turn on the Home LED and light the Power LED green at half intensity"
    assert oi.leds(oi.LED_DOCK, oi.POWER_GREEN, 128) == bytes([139, 4, 0, 128])
    # Digit LEDs ASCII: "To write ABCD to the display"
    assert oi.digit_leds_ascii("ABCD") == bytes([164, 65, 66, 67, 68])
