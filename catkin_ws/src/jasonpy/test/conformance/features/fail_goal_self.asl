// .fail_goal and .succeed_goal on the goal of the running plan itself, and on a goal below it
!start.

+!start
   <- !g(1);
      report(after_g1);
      !h;
      report(after_h);
      !a;
      report(after_a);
      !c;
      report(after_c).

+!g(X) <- report(g_before); .fail_goal(g(X)); report(g_after).
-!g(X) <- report(g_failed(X)).

+!h <- report(h_before); .succeed_goal(h); report(h_after).

+!a <- !b; report(a_after_b).
+!b <- report(b_before); .fail_goal(a); report(b_after).
-!a <- report(a_failed).

+!c <- !d; report(c_after_d).
+!d <- report(d_before); .succeed_goal(c); report(d_after).
