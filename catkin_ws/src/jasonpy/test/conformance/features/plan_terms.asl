// plan terms as Jason prints them: labels with source and url, told plans, .plan_label, .relevant_plans
@named[atomic] +!g(1) : true <- report(one); !h.
+!g(2) <- report(two).
+!h.

!start.

+!start
   <- .relevant_plans({+!g(_)}, Ps, Ls);
      report(plans(Ps));
      report(labels(Ls));
      .plan_label(P, named);
      report(label(P));
      .add_plan({@added +!k <- report(k)});
      .plan_label(P2, added);
      report(added(P2));
      .relevant_plans({+!h}, Hs);
      report(h(Hs));
      .add_plan("+!s <- report(s).", bob);
      .relevant_plans({+!s}, Ss);
      report(s(Ss));
      !k;
      !s.
