// A message whose content is a list: untell [a,b] is no literal (Jason logs a SEVERE error); the
// agent goes on: later messages and goals are handled.
b(1).
!start.
+!start <- report(started).
+!later <- report(later_ran).
+b(X)[source(S)] <- report(added(X,S)).
-b(X)[source(S)] <- report(removed(X,S)).
