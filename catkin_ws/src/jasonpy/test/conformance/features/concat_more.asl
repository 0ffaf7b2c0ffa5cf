// .concat: lists with an unbound result, strings into a bound result, a non-list after a list fails
!start.
+!start
   <- .concat([1], [], [2, 3], L);
      report(l(L));
      .concat("ab", "cd", "abcd");
      report(bound_ok);
      .concat(x, y, A);
      report(atoms(A));
      .concat([1], x, Bad);
      report(unreached(Bad)).
-!start[error(E)] <- report(failed(E)).
