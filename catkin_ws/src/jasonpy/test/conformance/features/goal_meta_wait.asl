// goal meta events around .wait: on a condition made true later, on an event, and a suspended goal resumed from outside
!c.
!e.
!t.

+!c <- .wait(go); report(c_go).
+!e <- .wait({+ev(X)}); report(e_got(X)).
+!t <- .suspend(c); +go; +ev(7); a1; .resume(c).

^!c[state(S)[reason(R)]] <- report(c(S, R)).
^!e[state(S)[reason(R)]] <- report(e(S, R)).
