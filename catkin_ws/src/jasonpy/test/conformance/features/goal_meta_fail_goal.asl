// goal meta events of .fail_goal and .succeed_goal: on another intention (with and without a -!g plan), and on the running goal itself
!a.
!b.
!c.

+!a <- !a2.
+!a2 <- a1; a2.
+!b <- !b2.
+!b2 <- a3; a4.
-!b2 <- report(b2_failed).
+!c <- .fail_goal(a2); .succeed_goal(b2); !c2.
+!c2 <- .succeed_goal(c2); report(not_here).

^!a[state(S)[reason(R)]] <- report(a(S, R)).
^!a2[state(S)[reason(R)]] <- report(a2(S, R)).
^!b[state(S)[reason(R)]] <- report(b(S, R)).
^!b2[state(S)[reason(R)]] <- report(b2(S, R)).
^!c2[state(S)[reason(R)]] <- report(c2(S, R)).
