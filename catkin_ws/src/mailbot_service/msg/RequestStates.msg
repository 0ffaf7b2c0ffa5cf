# Latched on request_states: the requests that changed (every open one in the first message after a start).
RequestState[] requests
