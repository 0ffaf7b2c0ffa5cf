# The Create 2's bumper (packet 7) and light bumper (packets 45-51), field for field as
# create_autonomy's ca_msgs/Bumper, so that tools written for it read ours.
std_msgs/Header header

# the two contact switches
bool is_left_pressed
bool is_right_pressed

# light bumper (infrared, a few cm ahead), left to right: true = something there
bool is_light_left
bool is_light_front_left
bool is_light_center_left
bool is_light_center_right
bool is_light_front_right
bool is_light_right

# their raw signals, 0..4095
uint16 light_signal_left
uint16 light_signal_front_left
uint16 light_signal_center_left
uint16 light_signal_center_right
uint16 light_signal_front_right
uint16 light_signal_right
