// messages with namespaced content: tell, untell and achieve of ns::b (and a tell of a list mixing namespaces) from another agent; .send of ns::b; askOne/askAll about ns beliefs
ns::k(7).
+ns::b(X)[source(S)] <- report(told(X, S)).
-ns::b(X)[source(S)] <- report(untold(X, S)).
+b(X)[source(S)] <- report(default_told(X, S)).
+!ns::g(X)[source(S)] <- report(asked_to(X, S)); .send(bob, tell, ns::done(X)).
+!g(X) <- report(default_goal(X)).
+!check <- .findall(X, ns::b(X), L); report(now(L)); .send(bob, tell, [ns::k(7), k(8)]).
