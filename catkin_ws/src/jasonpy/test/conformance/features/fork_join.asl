// .fork(and, ...) runs its bodies as new intentions and goes on when all are done; .fork(or, ...) when the first is
!start.
+!start
   <- report(before);
      .fork(and, { report(a1); report(a2) }, { report(b1) });
      report(after_and);
      .fork(or, { report(c1); report(c2); report(c3) }, { report(d1) });
      report(after_or).
