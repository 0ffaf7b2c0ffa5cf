// dropping, succeeding and failing intentions that wait in .wait
!w(1).
!w(2).
!top.
!boss.
+!top <- !w(3); report(top_after_w3).
+!w(N) <- .wait({+never}); report(woke(N)).
-!w(N) <- report(w_failed(N)).
+!boss
   <- report(boss);
      .drop_intention(w(1));
      .succeed_goal(w(2));
      .fail_goal(w(3));
      .findall(I, .intention(I, _), Is);
      report(left(Is)).
