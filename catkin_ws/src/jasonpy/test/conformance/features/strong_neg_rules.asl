// strong negation in rules, contexts and test goals; ~p and p kept apart
~open(door).
open(window).
closed(X) :- ~open(X).
!start.
+!start
   <- if (closed(door)) { report(door_closed) };
      if (not closed(window)) { report(window_not_closed) };
      ?~open(W);
      report(neg(W));
      +~open(box);
      .findall(X, ~open(X), Ns);
      report(negs(Ns));
      -~open(door);
      .findall(X, ~open(X), Ns2);
      report(negs2(Ns2)).
