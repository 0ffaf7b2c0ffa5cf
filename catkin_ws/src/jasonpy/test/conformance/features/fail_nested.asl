// a failure deep in a subgoal is handled by the nearest -!g plan up the stack
!top.
+!top <- !mid; report(top_after_mid).
+!mid <- !low; report(mid_after_low).
+!low <- .fail.
-!mid <- report(mid_recovered).
