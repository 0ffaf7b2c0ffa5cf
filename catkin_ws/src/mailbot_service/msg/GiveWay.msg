# The traffic manager asks robot `robot`, parked on the way of robot `waiter` (no way round it), to
# move to post `to`, the nearest free post off that way. The dispatcher sends it there when it is idle.
string robot
string to
string waiter
string reason
