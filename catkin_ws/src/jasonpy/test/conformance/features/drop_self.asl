// .drop_intention with no argument ends the running intention; .drop_all_events empties E
!a.
!b.
+!a <- report(a1); .drop_intention; report(a2).
+!b <- report(b1); !!c; !!d; .drop_all_events; report(b2).
+!c <- report(c).
+!d <- report(d).
