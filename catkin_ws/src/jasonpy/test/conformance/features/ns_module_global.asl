// the namespace directive, global: beliefs, rules, plans and goals of the block go into pub (its actions too); ::b, this_ns and default:: inside; arguments, lists and = operands stay default
b(0).
{ begin namespace(pub, global) }
  b(1).
  ::c(10).
  default::d(20).
  +!run <- ?b(X); report(in_pub(X)); ?default::b(Y); report(def(Y)); ?::c(Z); report(c(Z));
    .findall(V, b(V), L); report(args_default(L));
    K = c; report(unified(K)); report(this_ns, [b, c]);
    +::e(5); +e(6); .count(e(_), N); report(count_e_in_default(N)).
  +e(X) <- default::report(added_e(X)).
  !start.
  +!start <- report(started).
{ end }
!go.
+!go <- ?d(D); report(d_in_default(D)); !pub::run; ?pub::b(X); report(out(X));
  .findall(E, pub::e(E), EL); report(pub_e(EL));
  if (pub::c(10)) { report(c_in_pub) }; if (not c(_)) { report(no_c_in_default) }.
