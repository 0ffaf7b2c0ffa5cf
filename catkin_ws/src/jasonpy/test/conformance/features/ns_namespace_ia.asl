// .namespace(N): the belief base's namespaces in Jason's order (kqml is always there), one with plans only is none, one emptied stays; .namespace_set_prop / .namespace_get_prop
family::brother(bob).
zeta::x.
alpha::y :- true.
!go.
+plans_only::g <- report(never).
+!go <- .findall(N, .namespace(N), L); report(spaces(L));
  if (.namespace(family)) { report(family) };
  if (.namespace(plans_only)) { report(plans_only) } else { report(no_plans_only) };
  if (.namespace(default) & .namespace(kqml)) { report(default_and_kqml) };
  +late::z(1); -late::z(1); .findall(N2, .namespace(N2), L2); report(still(L2));
  .namespace_set_prop(family, uri, "http://x.org"); .namespace_set_prop(family, size, 3);
  .namespace_set_prop(family, uri, "http://y.org");
  .namespace_get_prop(family, uri, U); report(uri(U));
  .namespace_get_prop(family, colour, C, none); report(colour(C));
  .findall(K, .namespace_get_prop(family, K), KL); report(keys(KL));
  .findall(kv(K2, V2), .namespace_get_prop(family, K2, V2), KV); report(props(KV));
  if (.namespace_get_prop(family, missing, _)) { report(found) } else { report(missing_fails) }.
