// goal meta events of .suspend and .resume of a goal still an event: suspended, resumed, pending again
!b.
!c.
!d.

+!b <- .suspend(c); report(b1); .resume(c); report(b3).
+!c <- report(c_ran).
+!d <- report(d_ran).

^!c[state(S)[reason(R)]] <- report(c(S, R)).
