// .wait({+e}) binds the event's variables for the rest of the plan
!w1.
!w2.

+!w1 <- .wait({+go(X)}); report(w1_got(X)).
+!w2 <- report(w2_started); .wait({+!done(Y)}); report(w2_got(Y)).
+!tick(N) : N < 6 <- report(tick(N)); !tick(N + 1).
+!tick(6) <- +go(7); !done(8).
+!done(Z) <- report(done_plan(Z)).
+go(V) <- report(go_plan(V)).
