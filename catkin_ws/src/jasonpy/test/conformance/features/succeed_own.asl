// .succeed_goal on the running plan's own goal, from one and two levels down; .done in a subgoal
!start.

+!start
   <- !h;
      report(after_h);
      !c;
      report(after_c);
      !d;
      report(after_d).

+!h <- report(h_before); .succeed_goal(h); report(h_after).
+!c <- !e; report(c_after_e).
+!e <- report(e_before); .succeed_goal(c); report(e_after).
+!d <- report(d1); .done; report(d2).
