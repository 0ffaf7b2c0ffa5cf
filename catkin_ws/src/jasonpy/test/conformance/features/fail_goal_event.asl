// .fail_goal of a subgoal still waiting as an event (not yet planned): its event becomes the failure event; !! goals planned before the calls reach them
!x.
!y.

+!x <- !x2; report(x_after).
+!x2 <- a1.
-!x2 <- report(x2_recovered).
+!y <- .fail_goal(x2); !!z; !!w; .succeed_goal(z); .fail_goal(w); report(y_done).
+!z <- report(z_ran).
+!w <- report(w_ran).
-!w <- report(w_failed).
