// rules in namespaces: a rule head in ns, bodies reading ns and default beliefs, a module's rules reading their own namespace, rules through a variable namespace
b(1). b(2).
ns::b(3). ns::b(4).
ns::big(X) :- ns::b(X) & X > 3.
ns::any(X) :- b(X) | ns::b(X).
small(X) :- ns::b(X) & X < 4.
{ begin namespace(geo, global) }
  city(paris). city(rome).
  capital(C) :- city(C) & C \== rome.
  count(N) :- .count(city(_), N).
{ end }
geo::city(lima).
!go.
+!go <- .findall(X, ns::big(X), L1); report(big(L1));
  .findall(Y, ns::any(Y), L2); report(any(L2));
  .findall(Z, small(Z), L3); report(small(L3));
  if (big(_)) { report(big_in_default) } else { report(no_big_in_default) };
  .findall(C, geo::capital(C), L4); report(capitals(L4));
  ?geo::count(N); report(count(N));
  .findall(p(S,R), S::big(R), L5); report(through_var(L5));
  .count(ns::big(_), NB); report(count_rules(NB)).
