// mailbot_feedback: asl/mailbot.asl for the reasoner's action feedback (~action_feedback:=true).
//
// With feedback an action completes or fails when the robot says so (mailbot_agent.feedback), and
// a failed one fails its goal as in Jason: the goal's -! plan runs, its annotations
// error(action_failed), error_msg(WHY) and code(THE_ACTION). The plans below are mailbot.asl's,
// unchanged and in the same order; the failure plans at the end use those failures:
// a turn that fails (the translator's turn timeout: the line was never centred) is tried once more,
// and then the navigation goes on from wherever the robot is; a dock (or undock) the Create never
// confirms is reported and tried again; any other failed action on the way is reported and the
// goal goes on from the current perceptions.
// Without feedback every action succeeds, so this program behaves as mailbot.asl.

// ---- Listing 2. Collect and deliver mail plans
+!collectAndDeliverMail(SENDER,RECEIVER)
	:	(not charging)
	<-	.broadcast(tell, collectAndDeliverMail(receivedMission,SENDER,RECEIVER));
		+mailMission(SENDER,RECEIVER);
		!collectMail(SENDER);
		!deliverMail(RECEIVER);
		-mailMission(SENDER,RECEIVER);
		.broadcast(tell, mailUpdate(missionComplete,SENDER,RECEIVER)).

+!collectMail(SENDER)
	:	not haveMail
	<-	.broadcast(tell, collectMail(goingToSender,SENDER));
		!goTo(SENDER,1);
		+haveMail;
		.broadcast(tell, mailUpdate(gotMail,SENDER)).

+!collectMail(SENDER)
	:	haveMail
	<-	.broadcast(tell, collectMail(alreadyHaveMail,SENDER)).

+!deliverMail(RECEIVER)
	:	haveMail
	<-	.broadcast(tell, deliverMail(goingToReceiver,RECEIVER));
		!goTo(RECEIVER,1);
		-haveMail;
		.broadcast(tell, mailUpdate(delivered,RECEIVER)).

+!deliverMail(RECEIVER)
	:	not haveMail
	<-	.broadcast(tell, deliverMail(noMail,RECEIVER)).

// ---- Listing 3. Battery charging plans
+battery(low)
	:	(not charging) &
		dockStation(DOCK) &
		mailMission(SENDER,RECEIVER)
	<-	+charging;
		.broadcast(tell, batteryLow(duringMission,DOCK));
		.drop_all_intentions;
		!chargeBattery;
		-charging;
		.broadcast(tell, mailUpdate(resumingMission,SENDER,RECEIVER));
		!collectAndDeliverMail(SENDER,RECEIVER).

+battery(low)
	:	(not charging) &
		dockStation(DOCK) &
		not mailMission(SENDER,RECEIVER)
	<-	+charging;
		.broadcast(tell, batteryLow(idle,DOCK));
		!chargeBattery;
		-charging.

+battery(low)
	:	(not charging) &
		not dockStation(_)
	<-	.broadcast(tell, batteryLow(noDockKnown)).

+!chargeBattery
	:	(not battery(full)) &
		dockStation(DOCK) &
		(not docked)
	<-	.broadcast(tell, chargeBattery(goingToDock,DOCK));
		!goTo(DOCK,1);
		station(dock);
		+docked;
		.broadcast(tell, mailUpdate(docked,DOCK));
		!chargeBattery.

+!chargeBattery
	:	battery(full) & docked
	<-	.broadcast(tell, chargeBattery(undock));
		station(undock);
		-docked;
		.broadcast(tell, mailUpdate(undocked)).

// ---- Listing 4. Navigation plans
+!goTo(LOCATION,_)
	:	direction(unknown,_)
	<-	.broadcast(tell, goTo(setDestination,LOCATION));
		setDestination(LOCATION);
		!goTo(LOCATION,1).

+!goTo(LOCATION,_)
	:	direction(OLD,_) &
		(not (OLD = LOCATION))
	<-	.broadcast(tell, goTo(changeDestination,LOCATION,OLD));
		setDestination(LOCATION);
		!goTo(LOCATION,1).

+!goTo(LOCATION,_)
	:	direction(LOCATION,arrived)
	<-	.broadcast(tell, goTo(arrived,LOCATION));
		drive(stop).

+!goTo(LOCATION,_)
	:	direction(LOCATION,behind)
	<-	.broadcast(tell, goTo(behind,LOCATION));
		turn(left);
		!followPath;
		!goTo(LOCATION,1).

+!goTo(LOCATION,_)
	:	direction(LOCATION,forward)
	<-	.broadcast(tell, goTo(forward,LOCATION));
		drive(forward);
		!followPath;
		!goTo(LOCATION,1).

+!goTo(LOCATION,_)
	:	direction(LOCATION,DIRECTION) &
		((DIRECTION = left) | (DIRECTION = right))
	<-	.broadcast(tell, goTo(turn,LOCATION,DIRECTION));
		turn(DIRECTION);
		!followPath;
		!goTo(LOCATION,1).

+!goTo(LOCATION,WATCHDOG)
	:	(WATCHDOG > 20)
	<-	.broadcast(tell, goTo(watchdogOverflow,LOCATION,WATCHDOG));
		!followPath;
		!goTo(LOCATION,1).

// ---- Listing 5. Path following plans
+!followPath
	:	postPoint(A,B)
	<-	.broadcast(tell, followPath(atPostPoint,A,B));
		drive(stop).

+!followPath
	:	line(center) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(center));
		drive(forward);
		!followPath.

+!followPath
	:	line(lost) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(lost));
		drive(spiral);
		!followPath.

+!followPath
	:	line(across) & (not postPoint(_,_))
	<-	.broadcast(tell, followPath(across));
		drive(left);
		!followPath.

+!followPath
	:	line(DIRECTION) &
		((DIRECTION = left) | (DIRECTION = right)) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(correct,DIRECTION));
		drive(DIRECTION);
		!followPath.

// ---- Listing 6. Default plans
+!collectAndDeliverMail(SENDER,RECEIVER)
	<-	.broadcast(tell, collectAndDeliverMail(default,SENDER,RECEIVER));
		!collectAndDeliverMail(SENDER,RECEIVER).

+!goTo(LOCATION,WATCHDOG)
	<-	.broadcast(tell, goTo(default,LOCATION,WATCHDOG));
		!goTo(LOCATION, (WATCHDOG + 1)).

+!followPath
	<-	.broadcast(tell, followPath(default));
		!followPath.

+!chargeBattery
	<-	.broadcast(tell, chargeBattery(default));
		!chargeBattery.

+!collectMail(SENDER)
	<-	.broadcast(tell, collectMail(default,SENDER)).

+!deliverMail(RECEIVER)
	<-	.broadcast(tell, deliverMail(default,RECEIVER)).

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
