// !! chains: each !! is a new intention; they interleave in round robin with the first one
!a.
+!a <- !!b; report(a1); report(a2); report(a3).
+!b <- !!c; report(b1); report(b2).
+!c <- report(c1).
