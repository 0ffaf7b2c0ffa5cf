// plan annotations that change nothing here: [breakpoint], custom annotations, labels with terms
@p1[breakpoint] +!a <- report(a).
@p2[custom(1, "x")] +!b <- report(b).
@p3[breakpoint, atomic] +!c <- report(c1); report(c2).

!a.
!b.
!c.
