// A tell whose content is a list: no literal; the agent goes on.
!start.
+!start <- report(started).
+!later <- .count(_, N); report(later_ran); .findall(X, a[source(_)], L); report(L).
+b(X)[source(S)] <- report(added(X,S)).
