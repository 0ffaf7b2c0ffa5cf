// tail-recursion optimisation: last-step recursion, a non-last recursion, recursion through another goal
!count(0).

+!count(N) : N < 5 <- report(n(N)); !count(N + 1).
+!count(N) <- !ping(3).
+!ping(0) <- report(ping_end).
+!ping(N) <- !pong(N).
+!pong(N) <- report(pong(N)); !ping(N - 1).
