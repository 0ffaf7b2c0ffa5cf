// mailbot_feedback: asl/mailbot.asl for the reasoner's action feedback (~action_feedback:=true).
//
// With feedback an action completes or fails when the robot says so (mailbot_agent.feedback), and
// a failed one fails its goal as in Jason: the goal's -! plan runs, its annotations
// error(action_failed), error_msg(WHY) and code(THE_ACTION). mailbot.asl's plans come first,
// included unchanged and in the same order; the failure plans after them use those failures:
// a turn that fails (the translator's turn timeout: the line was never centred) is tried once more,
// and then the navigation goes on from wherever the robot is; a dock (or undock) the Create never
// confirms is reported and tried again; any other failed action on the way is reported and the
// goal goes on from the current perceptions.
// Without feedback every action succeeds, so this program behaves as mailbot.asl.


{ include("mailbot.asl") }

// ---- Action failures (action feedback only)
-!goTo(LOCATION,_)[error(action_failed), code(turn(DIRECTION)), error_msg(WHY)]
	<-	.broadcast(tell, goTo(turnFailed,LOCATION,DIRECTION,WHY));
		!retryTurn(DIRECTION);
		!followPath;
		!goTo(LOCATION,1).

-!goTo(LOCATION,_)[error(action_failed), error_msg(WHY)]
	<-	.broadcast(tell, goTo(actionFailed,LOCATION,WHY));
		!goTo(LOCATION,1).

+!retryTurn(DIRECTION)
	<-	.broadcast(tell, retryTurn(again,DIRECTION));
		turn(DIRECTION).

-!retryTurn(DIRECTION)[error(action_failed), error_msg(WHY)]
	<-	.broadcast(tell, mailUpdate(turnFailedTwice,DIRECTION,WHY)).

-!chargeBattery[error(action_failed), code(station(HOW)), error_msg(WHY)]
	:	dockStation(DOCK)
	<-	.broadcast(tell, mailUpdate(stationFailed,HOW,DOCK,WHY));
		!chargeBattery.

-!chargeBattery[error(action_failed), error_msg(WHY)]
	<-	.broadcast(tell, chargeBattery(actionFailed,WHY));
		!chargeBattery.
