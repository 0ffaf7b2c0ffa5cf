// a variable namespace X::b: in queries (each namespace in Jason's order), triggers, goals and contexts; ns::T binds T without the namespace; =.. with namespaces
b(0).
ns::b(1).
zz::b(2).
a1::b(3).
!go.
+!go <- .findall(N, N::b(_), L); report(spaces(L));
  .findall(p(N2,V), N2::b(V), L2); report(pairs(L2));
  ?N3::b(3); report(which(N3));
  .findall(T, zz::T, TL); report(terms(TL));
  NS = ns; ?NS::b(V4); report(bound_ns(V4));
  +NS::e(7);
  !NS::g(8);
  ns::b(1) =.. UL; report(univ(UL));
  b(0) =.. DL; report(univ_default(DL));
  if (B =.. [q, k, [1], []]) { report(built(B)) } else { report(a_default_var_takes_no_q_literal) };
  q::B1 =.. [q, k, [1], []]; report(built(B1)); report(q::B1);
  B2 =.. [default, k, [2], []]; report(built_default(B2));
  zz::B3 =.. [zz, b, [2], []]; if (zz::B3) { report(holds(B3)) }.
+N::e(X) : N \== default <- report(event_in(N, X)).
+!N::g(X) <- report(goal_in(N, X)).
