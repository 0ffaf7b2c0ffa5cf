// tail-recursive loops whose end fails: the failure is handled by the plan of the first call
!loop(0).
+!loop(N) : N < 3 <- report(n(N)); !loop(N + 1).
+!loop(N) <- .fail.
-!loop(N) <- report(failed_at(N)).
