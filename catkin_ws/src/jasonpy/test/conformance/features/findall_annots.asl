// .findall templates with annotations and sources, .setof removing duplicates of annotated terms
v(1)[a]. v(2)[b]. v(1)[c].
!start.
+!start
   <- .findall(X[A], v(X)[A], L1);
      report(l1(L1));
      .setof(X, v(X), L2);
      report(l2(L2));
      .findall(S, v(_)[source(S)], L3);
      report(l3(L3)).
