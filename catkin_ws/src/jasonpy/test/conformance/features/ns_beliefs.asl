// namespaces: beliefs and queries in ns::, kept apart from the default namespace; +, -, -+ and .abolish there; a default variable never takes ns::b; .sort orders by namespace first
b(0).
ns::b(1).
ns::b(2)[src(x)].
other::b(3).
!go.
+!go <- ?ns::b(X); report(first(X));
  ?b(D); report(default(D));
  .findall(Y, ns::b(Y), L); report(ns_all(L));
  .findall(Y2, other::b(Y2), L2); report(other_all(L2));
  .findall(A, ns::b(2)[A], AL); report(annots(AL));
  .count(ns::b(_), C); report(count(C));
  +ns::c(10); ?ns::c(Z); report(added(Z));
  if (c(_)) { report(c_in_default) } else { report(no_c_in_default) };
  -+ns::c(11); .findall(W, ns::c(W), WL); report(replaced(WL));
  -ns::b(1); .findall(V, ns::b(V), VL); report(after_del(VL));
  if (X2 = ns::b(2)) { report(bound(X2)) } else { report(not_bound) };
  if (ns::b(2) == ns::b(2)) { report(equal) };
  if (ns::b(2) \== other::b(2)) { report(different_ns) };
  .abolish(ns::b(_)); .count(ns::b(_), C2); .count(other::b(_), C3); report(abolished(C2, C3));
  report(ns::b(1)); report(lit(ns::b(1), other::~c, default::d));
  .sort([b, ns::a, zz::a(1), default::c, aa::z, ns::~a, q(1)], S); report(sorted(S)).
