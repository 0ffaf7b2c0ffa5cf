# One mail request as the dispatcher's store has it (mailbot_service.model.Request).
uint32 id
string sender
string receiver
string requester
string priority          # normal | urgent
float64 created          # wall time, s since the epoch
float64 updated
string state             # queued | assigned | collecting | carrying | delivered | failed | cancelled
string robot             # "" when none
uint32 attempts
float64 eta_pickup       # 0 when unknown
float64 eta_delivery     # 0 when unknown
bool returning           # cancelled after pick-up: the mail goes back to the sender
string reason            # why it entered its state (the history's last entry)
