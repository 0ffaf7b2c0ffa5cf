// while over a counter belief, over a condition on a list, and a while whose condition is false at once
c(0).

!start.

+!start
   <- while ( c(N) & N < 3 ) {
         report(c(N));
         -+c(N + 1)
      };
      L = [a, b];
      while ( .length(L, Len) & Len > 5 ) { report(never) };
      .findall(X, c(X), Cs);
      report(final(Cs)).
