// plan labels in a namespace block: a named plan's label takes the module's namespace (m::l, #1p::l), an unnamed one stays p__N; the same label in two namespaces is two plans; .plan_label, .relevant_plans and .remove_plan by it
@l +!g <- report(default_l).
{ begin namespace(m, global) }
  @l +!g <- report(m_l).
  @k[atomic] +!h <- report(m_k).
  +!anon <- report(anon).
{ end }
{ begin namespace(p, local) }
  @l +!g <- report(p_l).
  +!run <- .relevant_plans({+!g}, _, Ls); report(p_labels(Ls)); .plan_label(P, l); report(p_sees(P)).
{ end }
!go.
+!go <- !g; !m::g; !m::h; !m::anon; !p::run;
  .relevant_plans({+!m::g}, _, Ls); report(labels(Ls));
  .relevant_plans({+!m::h}, _, Hs); report(hs(Hs));
  .relevant_plans({+!m::anon}, _, As); .length(As, NA); report(anon_plans(NA));
  .plan_label(P, m::l); report(plan(P));
  .plan_label(P2, l); report(plan_default(P2));
  if (.plan_label(P, _)) { report(label_of_m_plan) } else { report(no_default_var_takes_m_label) };
  if (.plan_label(_, m::nosuch)) { report(found) } else { report(no_m_nosuch) };
  .remove_plan(m::l); .relevant_plans({+!m::g}, _, Ls2); report(after(Ls2));
  .relevant_plans({+!g}, _, Ls3); report(default_still(Ls3));
  .findall(lab(NS, F), (.plan_label(_, L) & L =.. [NS, F, _, _] & NS \== default), NL); report(ns_labels(NL));
  .add_plan({@l2 +!m::g <- report(added)}); .relevant_plans({+!m::g}, _, Ls4); report(re_added(Ls4)); !m::g;
  .add_plan({@l +!m::g <- report(added_again)}).
-!go[error_msg(M)] <- report(failed(M)).
