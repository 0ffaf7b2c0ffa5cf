// mailbot: the paper's agent program (Listings 2-6, section 5.7), in the paper's plan order.
//
// What the paper added and this file keeps (section 6.4.2): every plan starts by broadcasting a
// progress message naming its goal and which plan ran, GOAL(PLAN, ARGS...). The plan-usage figure
// (Figure 9) is counted from exactly these. Milestones within a plan are mailUpdate(WHAT, ...)
// messages; they are not plan executions.
// The battery plans believe `charging` before they report, so that a battery(low) perceived again
// in the next cycle (SAVI's percepts flicker with each sensor's rate) finds `charging` and is ignored.
// Added beyond the listings: a battery(low) plan for when no dock is known, which reports it
// instead of doing nothing (Listing 3 alone silently ignores the event).
// Written `&` where the paper typesets "and" (Jason has no "and").
// Added for people, carts and stairs (the Safety plans at the end, and the first two plans of
// Listing 5): the driver itself stops forward motion on a bump, cliff or wheel drop; these plans
// decide what comes next. blockedAfter(N): seconds an obstacle may stand on the tape before the
// robot reports mailUpdate(blocked, Destination) (it keeps waiting after that).

blockedAfter(10).

// Where the robot is heading, for reports made between post points (direction/2 is perceived on them only).
destination(DOCK) :- charging & dockStation(DOCK).
destination(RECEIVER) :- (not charging) & mailMission(_,RECEIVER) & haveMail.
destination(SENDER) :- (not charging) & mailMission(SENDER,_) & (not haveMail).

// Added: cycles the line has been lost since it was last centred (followPath's creep and search plans).
tapeEnd(0).

// Added: a search that has not found the line after this many plans (some 30 s of spiral, which
// by then has swept 30 cm round where the line was lost: a line not found by then is not near, and
// further loops would reach the walls of a tunnel) gives the mission up and says so, rather than
// wander on: mailUpdate(failed, lineLost) to the user and the dispatcher, which reassigns the mail.
lostLimit(150).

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
		not mailMission(SENDER,RECEIVER)   // lint: ignore singleton (named as in Listing 3: no mission at all)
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
		-+tapeEnd(0);   // added: the count left from the way onto the dock (the line lost under it) cut the
		                // creep short as the robot backed off, the line again lost under it: a spiral search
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

// Added for a fleet on single-lane tapes: the traffic manager holds the next edge or post for
// another robot (direction(_,wait), only with the navigator's ~traffic). Stop at the post and look
// again in a second; the navigator asks the manager again at each post point, and the direction
// perceived once it grants the way takes the robot on.
+!goTo(LOCATION,_)
	:	direction(LOCATION,wait)
	<-	.broadcast(tell, goTo(wait,LOCATION));
		drive(stop);
		.wait(1000);
		!goTo(LOCATION,1).

+!goTo(LOCATION,_)
	:	direction(LOCATION,behind)
	<-	.broadcast(tell, goTo(behind,LOCATION));
		turn(around);   // changed from the listing's turn(left), which stops on a branch on the left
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

// Added: between post points with no direction perceived (a battery low or a new mission mid-edge,
// backing off the dock), the line leads to the next post point, where the navigator answers: follow
// it at once rather than count the watchdog up to 21 first.
+!goTo(LOCATION,_)
	:	(not direction(_,_)) & (not postPoint(_,_)) & line(_)
	<-	.broadcast(tell, goTo(betweenPosts,LOCATION));
		!followPath;
		!goTo(LOCATION,1).

+!goTo(LOCATION,WATCHDOG)
	:	(WATCHDOG > 20)
	<-	.broadcast(tell, goTo(watchdogOverflow,LOCATION,WATCHDOG));
		!followPath;
		!goTo(LOCATION,1).

// ---- Listing 5. Path following plans
// (the first two are the Safety additions: nothing is followed while lifted or blocked)
+!followPath
	:	liftedUp
	<-	.broadcast(tell, followPath(lifted));
		drive(stop);
		.wait(500);
		!followPath.

+!followPath
	:	obstacle(front)
	<-	.broadcast(tell, followPath(blocked));
		drive(stop);
		!waitForWay(0);
		!followPath.

+!followPath
	:	postPoint(A,B)
	<-	.broadcast(tell, followPath(atPostPoint,A,B));
		drive(stop).    // the creep count goes on (no -+tapeEnd(0) here): a line lost just after
		                // leaving a post, at a turn, is searched for after the creeps left, not after
		                // 3 more straight on (tried: tunnels' clean max cross-track 1.9 -> 5.6 cm)

+!followPath
	:	line(center) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(center));
		-+tapeEnd(0);
		drive(forward);
		!followPath.

// Added: the tape ends under the sensor bar (12 cm ahead of the wheels) some centimetres before the
// code of the post there is all in view (a corner, a T, a dead end): a line lost after it was
// centred is driven on for 3 more plans (about 12 cm) before the spiral search begins.
+!followPath
	:	line(lost) & tapeEnd(N) & (N < 3) & (not postPoint(_,_))
	<-	.broadcast(tell, followPath(creep,N));
		-+tapeEnd(N+1);
		drive(forward);
		!followPath.

+!followPath
	:	line(lost) & tapeEnd(N) & lostLimit(L) & (N >= L) & (not postPoint(_,_))
	<-	-+tapeEnd(0);
		.abolish(mailMission(_,_));
		drive(stop);
		.broadcast(tell, mailUpdate(failed,lineLost));
		.drop_all_intentions;   // the others (a battery plan waiting on this one)...
		.drop_intention.        // ...and this one, which would go on to goTo the destination

+!followPath
	:	line(lost) & tapeEnd(N) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(lost));
		-+tapeEnd(N+1);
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

// ---- Safety. An obstacle ahead: stop, wait, look again each second; report once at blockedAfter.
+!waitForWay(T)
	:	obstacle(front) &
		blockedAfter(N) &
		(T == N) &
		destination(POST)
	<-	.broadcast(tell, mailUpdate(blocked,POST));
		.wait(1000);
		!waitForWay(T + 1).

+!waitForWay(T)
	:	obstacle(front) &
		blockedAfter(N) &
		(T == N)
	<-	.broadcast(tell, mailUpdate(blocked,unknown));
		.wait(1000);
		!waitForWay(T + 1).

+!waitForWay(T)
	:	obstacle(front)
	<-	.broadcast(tell, waitForWay(waiting,T));
		drive(stop);
		.wait(1000);
		!waitForWay(T + 1).

+!waitForWay(T)
	<-	.broadcast(tell, waitForWay(clear,T)).

// A cliff: the mission stops, the robot backs off the edge and says where the edge was seen.
+cliff(SIDE)
	:	(not cliffStop) &
		(not liftedUp)
	<-	+cliffStop;
		.broadcast(tell, cliffAhead(backingOff,SIDE));
		.drop_all_intentions;
		drive(backward);
		.wait(1000);
		drive(stop);
		.broadcast(tell, mailUpdate(cliff,SIDE));
		-cliffStop.

// Lifted: everything stops (Listing 5's first plan) until the robot is set down again.
+lifted
	:	not liftedUp
	<-	+liftedUp;
		.broadcast(tell, mailUpdate(lifted));
		drive(stop).

-lifted
	:	liftedUp
	<-	-liftedUp;
		.broadcast(tell, mailUpdate(setDown)).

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
