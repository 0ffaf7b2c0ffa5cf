# Define a song (OI opcode 140), field for field as ca_msgs/DefineSong.
uint8 song            # song number, 0..4 on the Create 2
uint8 length          # number of notes, 1..16
uint8[] notes         # MIDI note numbers; outside 31..127 is a rest
float32[] durations   # seconds each, at most 255/64
