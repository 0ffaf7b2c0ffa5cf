# The outcome of one Action request. FAILED and TIMED_OUT fail the action as Jason does: the
# intention's -!goal plan runs with error(action_failed) and error_msg(reason) in its annotations.
uint8 SUCCEEDED = 0
uint8 FAILED = 1
uint8 TIMED_OUT = 2

uint64 id        # the request's id
uint8 status
string reason    # why it failed or timed out (empty on success)
