// the namespace directive, local: a hidden name (#1priv) no variable takes; priv:: in this file is that namespace; a second local one numbered #2, a block reopened keeps its number
{ begin namespace(priv, local) }
  b(1).
  +!run <- ?b(X); report(in_priv(X)); !priv::more.
  +!more <- report(more).
{ end }
{ begin namespace(sec, local) }
  b(2).
  +!run <- report(in_sec).
{ end }
{ begin namespace(priv, local) }
  c(3).
{ end }
{ begin namespace(shared) }
  b(4).
{ end }
!go.
+!go <- !priv::run; ?priv::b(X); report(out(X)); ?priv::c(C); report(c(C)); !sec::run;
  .findall(N, N::b(_), L); report(visible(L));
  if (.namespace(priv)) { report(priv_is_a_namespace) } else { report(priv_is_hidden) };
  if (.namespace(shared)) { report(shared_is_a_namespace) }.
