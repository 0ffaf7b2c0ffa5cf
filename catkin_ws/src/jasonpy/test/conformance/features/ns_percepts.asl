// percepts in a namespace: ns::p(1) perceived goes into ns with source(percept), apart from p(1); its deletion event is rebuilt without the namespace (Jason's buf), so only -p plans hear it
+ns::p(X)[source(S)] <- report(ns_p(X, S)).
+p(X) <- report(p(X)).
-ns::p(X) <- report(never_gone_ns_p(X)).
-p(X) <- report(gone_p(X)).
+!check <- .findall(X, ns::p(X)[source(percept)], L); .findall(Y, p(Y), L2); report(now(L, L2)).
