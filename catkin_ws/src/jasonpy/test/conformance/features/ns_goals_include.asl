// namespaces with goals and includes: { include } inside a namespace block loads the file into it; .intend, .desire, .drop_desire, .succeed_goal and !! on ns::g goals; an askOne answered by a +?ns::q plan
{ begin namespace(lib) }
{ include("ns_goals_include.inc") }
{ end }
+?ns::q(X) <- X = 42.
!go.
+!go <- ?lib::c(C); report(inc(C)); !lib::inc_goal;
  !!ns::long; .intend(ns::long); report(intends); if (.intend(long)) { report(wrong) };
  .desire(ns::long); .drop_desire(ns::long); if (not .intend(ns::long)) { report(dropped) };
  !!ns::s; .succeed_goal(ns::s); report(succeeded).
+!ns::long <- .wait(100000).
+!ns::s <- .wait(100000).
-!ns::long <- report(never).
