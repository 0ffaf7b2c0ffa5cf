// goal meta events of .drop_desire and .drop_all_intentions, and a meta plan added at run time with .add_plan
!p.
!q.
!r.

+!p <- a1; !p2.
+!p2 <- a2; a3; a4; a5.
+!q <- a6; a7; a8; a9; a10; a11; a12.
+!r <- .add_plan({ ^!q[state(S)] <- report(q(S)) }); .drop_desire(p); a0; .drop_all_intentions.

^!p[state(S)[reason(R)]] <- report(p(S, R)).
^!p2[state(S)[reason(R)]] <- report(p2(S, R)).
