// .fail_goal of a goal with a -!g plan, from another intention, while that goal's intention waits for an action
!x.
!y.

+!x <- !x2; report(x_after).
+!x2 <- a1; a2.
-!x2 <- report(x2_recovered).
+!y <- .fail_goal(x2).

^!x[state(S)[reason(R)]] <- report(x(S, R)).
^!x2[state(S)[reason(R)]] <- report(x2(S, R)).
