// .findall / .setof / .count over rules, conjunctions, disjunctions and not
edge(a, b). edge(b, c). edge(a, c). edge(c, d).
reach(X, Y) :- edge(X, Y).
reach(X, Y) :- edge(X, Z) & reach(Z, Y).

!start.

+!start
   <- .findall(Y, reach(a, Y), L1);
      report(reach_a(L1));
      .setof(Y, reach(a, Y), L2);
      report(set_a(L2));
      .count(reach(_, d), N);
      report(to_d(N));
      .findall(X, edge(X, _) & not edge(_, X), Roots);
      report(roots(Roots));
      .findall(p(X, Y), (edge(X, Y) | edge(Y, X)) & X == c, Cs);
      report(around_c(Cs));
      .findall(X, edge(X, zzz), None);
      report(none(None)).
