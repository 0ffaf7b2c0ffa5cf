// tell of a belief already believed from self: source merged, event only for the new source; untell of self source by others
b(1).
+b(X)[source(S)] <- report(added(X, S)).
-b(X)[source(S)] <- report(removed(X, S)).

!check.
+!check <- .wait(5 > 6, 1000000); report(unreached).
-!check <- report(check_failed).
