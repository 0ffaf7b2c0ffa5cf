# An action the agent asks for in feedback mode (~action_feedback): the intention that executes it
# waits for the ActionStatus with the same id on action_status.
uint64 id        # fresh for each request of a reasoner run
string action    # the ground literal, as on the plain actions topic: drive(forward)
