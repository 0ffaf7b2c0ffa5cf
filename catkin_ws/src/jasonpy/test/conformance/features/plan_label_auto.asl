// plan labels made by the plan library: @[atomic] alone gets p__N with its annotations, numbered in file order across namespace blocks; a label written p__2 is skipped
+!a <- report(a).
@p__2 +!b <- report(b).
+!c <- report(c).
{ begin namespace(m, global) }
  @[atomic] +!d <- report(d1); report(d2).
  @[breakpoint, x(1)] +!e.
{ end }
+!f <- report(f).
!go.
+!go <- !a; !b; !c; !m::d; !f;
  .relevant_plans({+!a}, _, A); .relevant_plans({+!b}, _, B); .relevant_plans({+!c}, _, C);
  .relevant_plans({+!m::d}, _, D); .relevant_plans({+!m::e}, _, E); .relevant_plans({+!f}, _, F);
  report(labels(A, B, C, D, E, F));
  .add_plan("@[atomic] +!h <- report(h)."); .relevant_plans({+!h}, _, H); report(added(H)); !h;
  .add_plan({@[atomic] +!k <- report(k)}); .relevant_plans({+!k}, _, K); report(term(K)); !k.
