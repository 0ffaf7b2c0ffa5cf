// goal meta events with tail recursion (each call achieved) and a goal no plan is applicable for
!count(2).
!nope(1).

+!count(0).
+!count(N) : N > 0 <- !count(N-1).
+!nope(X) : X > 5 <- a.
-!nope(X) <- report(nope_failed(X)).

^!count(N)[state(S)[reason(R)]] <- report(count(N, S, R)).
^!nope(X)[state(S)[reason(R)]] <- report(nope(X, S, R)).
