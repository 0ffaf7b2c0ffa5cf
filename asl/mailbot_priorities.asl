// mailbot_priorities: mailbot.asl (the paper's Listings 2-6) with a priority on every plan's label,
// so that what the agent does no longer depends on the order its plans are written in (the paper's
// section 8.2; jasonpy/semantics/priorities.py): the applicable plan of highest priority is chosen,
// the event whose best plan is highest is handled first, the intention whose top plan is highest runs.
// `@label[priority(N)]` is Jason's syntax: Jason loads this file too (and ignores the priorities).
//
// Bands, as SAVI's later SaviAgentBrain ordered its plan categories:
//   safety 500-599 > battery 400-499 > mission 300-399 > navigation 200-299 > movement 100-199.
// The safety plans (obstacle, cliff, lifted; mailbot.asl's Safety section) are in the top band; the two
// followPath plans that hold the robot while lifted or blocked are the highest of the movement band,
// so that a followPath event is not promoted above the battery's. Within a band, plans for the same trigger have distinct priorities in the
// order mailbot.asl writes them (the default plan lowest), so shuffling the plans changes nothing:
// test/test_priorities.py checks it on every conformance scenario.
// The plans are mailbot.asl's, unchanged: see that file for what each does.

blockedAfter(10).

// Where the robot is heading, for reports made between post points (direction/2 is perceived on them only).
destination(DOCK) :- charging & dockStation(DOCK).
destination(RECEIVER) :- (not charging) & mailMission(_,RECEIVER) & haveMail.
destination(SENDER) :- (not charging) & mailMission(SENDER,_) & (not haveMail).

// Added: cycles the line has been lost since it was last centred (followPath's creep and search plans).
tapeEnd(0).

// Added: a search that has not found the line after this many plans gives the mission up (mailbot.asl).
lostLimit(150).

// ---- Listing 2. Collect and deliver mail plans
@collectAndDeliverMail_receivedMission[priority(302)]
+!collectAndDeliverMail(SENDER,RECEIVER)
	:	(not charging)
	<-	.broadcast(tell, collectAndDeliverMail(receivedMission,SENDER,RECEIVER));
		+mailMission(SENDER,RECEIVER);
		!collectMail(SENDER);
		!deliverMail(RECEIVER);
		-mailMission(SENDER,RECEIVER);
		.broadcast(tell, mailUpdate(missionComplete,SENDER,RECEIVER)).

@collectMail_goingToSender[priority(303)]
+!collectMail(SENDER)
	:	not haveMail
	<-	.broadcast(tell, collectMail(goingToSender,SENDER));
		!goTo(SENDER,1);
		+haveMail;
		.broadcast(tell, mailUpdate(gotMail,SENDER)).

@collectMail_alreadyHaveMail[priority(302)]
+!collectMail(SENDER)
	:	haveMail
	<-	.broadcast(tell, collectMail(alreadyHaveMail,SENDER)).

@deliverMail_goingToReceiver[priority(303)]
+!deliverMail(RECEIVER)
	:	haveMail
	<-	.broadcast(tell, deliverMail(goingToReceiver,RECEIVER));
		!goTo(RECEIVER,1);
		-haveMail;
		.broadcast(tell, mailUpdate(delivered,RECEIVER)).

@deliverMail_noMail[priority(302)]
+!deliverMail(RECEIVER)
	:	not haveMail
	<-	.broadcast(tell, deliverMail(noMail,RECEIVER)).

// ---- Listing 3. Battery charging plans
@batteryLow_duringMission[priority(403)]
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

@batteryLow_idle[priority(402)]
+battery(low)
	:	(not charging) &
		dockStation(DOCK) &
		not mailMission(SENDER,RECEIVER)   // lint: ignore singleton (named as in Listing 3: no mission at all)
	<-	+charging;
		.broadcast(tell, batteryLow(idle,DOCK));
		!chargeBattery;
		-charging.

@batteryLow_noDockKnown[priority(401)]
+battery(low)
	:	(not charging) &
		not dockStation(_)
	<-	.broadcast(tell, batteryLow(noDockKnown)).

@chargeBattery_goingToDock[priority(403)]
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

@chargeBattery_undock[priority(402)]
+!chargeBattery
	:	battery(full) & docked
	<-	.broadcast(tell, chargeBattery(undock));
		station(undock);
		-docked;
		-+tapeEnd(0);   // the count left from the way onto the dock (mailbot.asl)
		.broadcast(tell, mailUpdate(undocked)).

// ---- Listing 4. Navigation plans
@goTo_setDestination[priority(209)]
+!goTo(LOCATION,_)
	:	direction(unknown,_)
	<-	.broadcast(tell, goTo(setDestination,LOCATION));
		setDestination(LOCATION);
		!goTo(LOCATION,1).

@goTo_changeDestination[priority(208)]
+!goTo(LOCATION,_)
	:	direction(OLD,_) &
		(not (OLD = LOCATION))
	<-	.broadcast(tell, goTo(changeDestination,LOCATION,OLD));
		setDestination(LOCATION);
		!goTo(LOCATION,1).

@goTo_arrived[priority(207)]
+!goTo(LOCATION,_)
	:	direction(LOCATION,arrived)
	<-	.broadcast(tell, goTo(arrived,LOCATION));
		drive(stop).

// (priority above every other goTo plan: none of them applies with direction(LOCATION,wait) but the
// watchdog's and the default, which would drive on into the other robot's way)
@goTo_wait[priority(210)]
+!goTo(LOCATION,_)
	:	direction(LOCATION,wait)
	<-	.broadcast(tell, goTo(wait,LOCATION));
		drive(stop);
		.wait(1000);
		!goTo(LOCATION,1).

@goTo_behind[priority(206)]
+!goTo(LOCATION,_)
	:	direction(LOCATION,behind)
	<-	.broadcast(tell, goTo(behind,LOCATION));
		turn(around);   // changed from the listing's turn(left), which stops on a branch on the left
		!followPath;
		!goTo(LOCATION,1).

@goTo_forward[priority(205)]
+!goTo(LOCATION,_)
	:	direction(LOCATION,forward)
	<-	.broadcast(tell, goTo(forward,LOCATION));
		drive(forward);
		!followPath;
		!goTo(LOCATION,1).

@goTo_turn[priority(204)]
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
@goTo_betweenPosts[priority(203)]
+!goTo(LOCATION,_)
	:	(not direction(_,_)) & (not postPoint(_,_)) & line(_)
	<-	.broadcast(tell, goTo(betweenPosts,LOCATION));
		!followPath;
		!goTo(LOCATION,1).

@goTo_watchdogOverflow[priority(202)]
+!goTo(LOCATION,WATCHDOG)
	:	(WATCHDOG > 20)
	<-	.broadcast(tell, goTo(watchdogOverflow,LOCATION,WATCHDOG));
		!followPath;
		!goTo(LOCATION,1).

// ---- Listing 5. Path following plans
// (the first two: nothing is followed while lifted or blocked)
@followPath_lifted[priority(110)]
+!followPath
	:	liftedUp
	<-	.broadcast(tell, followPath(lifted));
		drive(stop);
		.wait(500);
		!followPath.

@followPath_blocked[priority(109)]
+!followPath
	:	obstacle(front)
	<-	.broadcast(tell, followPath(blocked));
		drive(stop);
		!waitForWay(0);
		!followPath.

@followPath_atPostPoint[priority(108)]
+!followPath
	:	postPoint(A,B)
	<-	.broadcast(tell, followPath(atPostPoint,A,B));
		drive(stop).    // the creep count goes on (no -+tapeEnd(0) here): a line lost just after
		                // leaving a post, at a turn, is searched for after the creeps left, not after
		                // 3 more straight on (tried: tunnels' clean max cross-track 1.9 -> 5.6 cm)

@followPath_center[priority(107)]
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
@followPath_creep[priority(106)]
+!followPath
	:	line(lost) & tapeEnd(N) & (N < 3) & (not postPoint(_,_))
	<-	.broadcast(tell, followPath(creep,N));
		-+tapeEnd(N+1);
		drive(forward);
		!followPath.

@followPath_lostForGood[priority(105)]
+!followPath
	:	line(lost) & tapeEnd(N) & lostLimit(L) & (N >= L) & (not postPoint(_,_))
	<-	-+tapeEnd(0);
		.abolish(mailMission(_,_));
		drive(stop);
		.broadcast(tell, mailUpdate(failed,lineLost));
		.drop_all_intentions;
		.drop_intention.

@followPath_lost[priority(104)]
+!followPath
	:	line(lost) & tapeEnd(N) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(lost));
		-+tapeEnd(N+1);
		drive(spiral);
		!followPath.

@followPath_across[priority(103)]
+!followPath
	:	line(across) & (not postPoint(_,_))
	<-	.broadcast(tell, followPath(across));
		drive(left);
		!followPath.

@followPath_correct[priority(102)]
+!followPath
	:	line(DIRECTION) &
		((DIRECTION = left) | (DIRECTION = right)) &
		(not postPoint(_,_))
	<-	.broadcast(tell, followPath(correct,DIRECTION));
		drive(DIRECTION);
		!followPath.

// ---- Safety. An obstacle ahead: stop, wait, look again each second; report once at blockedAfter.
@waitForWay_reportBlocked[priority(554)]
+!waitForWay(T)
	:	obstacle(front) &
		blockedAfter(N) &
		(T == N) &
		destination(POST)
	<-	.broadcast(tell, mailUpdate(blocked,POST));
		.wait(1000);
		!waitForWay(T + 1).

@waitForWay_reportBlockedUnknown[priority(553)]
+!waitForWay(T)
	:	obstacle(front) &
		blockedAfter(N) &
		(T == N)
	<-	.broadcast(tell, mailUpdate(blocked,unknown));
		.wait(1000);
		!waitForWay(T + 1).

@waitForWay_waiting[priority(552)]
+!waitForWay(T)
	:	obstacle(front)
	<-	.broadcast(tell, waitForWay(waiting,T));
		drive(stop);
		.wait(1000);
		!waitForWay(T + 1).

@waitForWay_clear[priority(551)]
+!waitForWay(T)
	<-	.broadcast(tell, waitForWay(clear,T)).

// A cliff: the mission stops, the robot backs off the edge and says where the edge was seen.
@cliff_backOff[priority(590)]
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
@lifted_stop[priority(592)]
+lifted
	:	not liftedUp
	<-	+liftedUp;
		.broadcast(tell, mailUpdate(lifted));
		drive(stop).

@setDown_resume[priority(591)]
-lifted
	:	liftedUp
	<-	-liftedUp;
		.broadcast(tell, mailUpdate(setDown)).

// ---- Listing 6. Default plans
@collectAndDeliverMail_default[priority(301)]
+!collectAndDeliverMail(SENDER,RECEIVER)
	<-	.broadcast(tell, collectAndDeliverMail(default,SENDER,RECEIVER));
		!collectAndDeliverMail(SENDER,RECEIVER).

@goTo_default[priority(201)]
+!goTo(LOCATION,WATCHDOG)
	<-	.broadcast(tell, goTo(default,LOCATION,WATCHDOG));
		!goTo(LOCATION, (WATCHDOG + 1)).

@followPath_default[priority(101)]
+!followPath
	<-	.broadcast(tell, followPath(default));
		!followPath.

@chargeBattery_default[priority(401)]
+!chargeBattery
	<-	.broadcast(tell, chargeBattery(default));
		!chargeBattery.

@collectMail_default[priority(301)]
+!collectMail(SENDER)
	<-	.broadcast(tell, collectMail(default,SENDER)).

@deliverMail_default[priority(301)]
+!deliverMail(RECEIVER)
	<-	.broadcast(tell, deliverMail(default,RECEIVER)).
