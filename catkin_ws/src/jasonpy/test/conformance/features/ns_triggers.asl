// namespaces in plan triggers and contexts: +ns::b and -ns::b plans, +!ns::g goals, contexts with ns::b and not ns::c; a default plan does not fire for ns::b
ns::limit(2).
!go.
+!go <- +ns::b(1); +b(2); !ns::g(5); !g(6); !ns::check(1); !ns::check(3); -ns::b(1); +ns::c; !ns::check(1).
+ns::b(X) <- report(ns_added(X)).
+b(X) <- report(default_added(X)).
-ns::b(X) <- report(ns_removed(X)).
+!ns::g(X) <- report(ns_goal(X)).
+!g(X) <- report(default_goal(X)).
+!ns::check(X) : ns::limit(L) & X < L & not ns::c <- report(below(X)).
+!ns::check(X) : ns::c & ns::limit(L) <- report(c_set(X, L)).
+!ns::check(X) <- report(otherwise(X)).
