// .relevant_plan (one solution per plan), .relevant_rules, .belief with a fact-rule
@a1 +!go(1) <- report(one).
@a2 +!go(N) : N > 1 <- report(more).
r(X) :- X > 1.
r(0).

!start.

+!start
   <- .findall(L, (.relevant_plan({+!go(_)}, P) & .plan_label(P, L)), Ls);
      report(labels(Ls));
      .count(.relevant_plan({+!go(5)}, _), N);
      report(count(N));
      .relevant_rules(r(_), Rs);
      .length(Rs, RN);
      report(rules(RN)).
