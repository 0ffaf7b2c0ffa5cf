# The Create 2's four cliff sensors (packets 9-12): true = no floor under that sensor.
# ca_msgs has no cliff message (its driver never published them); the names follow Bumper's.
std_msgs/Header header
bool is_cliff_left
bool is_cliff_front_left
bool is_cliff_front_right
bool is_cliff_right
