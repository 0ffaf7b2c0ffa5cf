// .intend and .desire: running intentions, goals waiting as events, goals of suspended intentions
!a.
!b.

+!a <- !a2.
+!a2 <- .wait({+go}); report(a_done).
+!b
   <- if (.intend(a2)) { report(intends_a2) };
      if (.desire(a)) { report(desires_a) };
      if (not .intend(zzz)) { report(not_zzz) };
      !!c;
      if (.desire(c)) { report(desires_c_as_event) };
      if (not .intend(c)) { report(not_yet_intended_c) };
      +go.
+!c <- report(c).
