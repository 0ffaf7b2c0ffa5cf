// .range as a generator: in for, in .findall, in a rule body and in a plan context
three(X) :- .range(X, 1, 3) & X > 2.

!start.

+!start
   <- for ( .range(I, 1, 3) ) { report(i(I)) };
      .findall(X, .range(X, 0, 10, 3), L);
      report(steps(L));
      for ( .range(J, 3, 1, -1) ) { report(down(J)) };
      ?three(T);
      report(rule(T));
      !ctx;
      for ( .member(M, [a, b]) ) { report(m(M)) };
      .range(5, 1, 9);
      report(in_range);
      report(done).

+!ctx : .range(X, 5, 7) & X > 5 <- report(ctx(X)).
