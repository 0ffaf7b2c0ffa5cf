// .wait on a condition already true, on a condition made true later, and on an event with a long timeout
!w1.
!w2.
!w3.
ready(0).
+!w1 <- .wait(ready(X)); report(w1(X)).
+!w2 <- .wait(ready(N) & N > 2); report(w2(N)).
+!w3 <- .wait({+ping}, 1000000); report(w3_ping).
+!tick(N) : N < 5 <- -+ready(N); !tick(N + 1).
+!tick(5) <- +ping.
