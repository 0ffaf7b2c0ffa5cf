# Play a song defined before (OI opcode 141), as ca_msgs/PlaySong.
uint8 song
