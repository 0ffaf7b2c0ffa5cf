// [atomic] plans run to their end before any other intention gets a turn
!a.
!b.

@pa[atomic] +!a <- report(a1); report(a2); report(a3).
+!b <- report(b1); report(b2); report(b3); !c.
@pc[atomic] +!c <- report(c1); !d; report(c2).
+!d <- report(d1).
+!tick <- report(tick).
