// goal meta events around test goals: a +?q plan's event is announced as ^!q pending (Jason's goalStarted), ^?q plans
!t.

+!t <- ?q(X); report(got(X)); ?r(Y); report(got(Y)).
+?q(1).
r(2).

^!q(_)[state(S)[reason(R)]] <- report(q_achieve(S, R)).
^?q(X)[state(S)[reason(R)]] <- report(q_test(X, S, R)).
