// .belief (facts only, never rules), .asserta / .assertz (front and end, external events)
p(1).
p(2).
q(X) :- p(X).

!start.

+!start
   <- .findall(X, .belief(p(X)), Ps);
      report(beliefs(Ps));
      if (not .belief(q(_))) { report(rules_are_not_beliefs) };
      .asserta(p(0));
      .assertz(p(3));
      .findall(X, p(X), All);
      report(all(All));
      .asserta(p(0));
      report(done).

+p(N) : N == 0 | N == 3 <- report(event(N)).
