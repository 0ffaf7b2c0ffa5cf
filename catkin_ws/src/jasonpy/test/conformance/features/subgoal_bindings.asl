// bindings returned through nested subgoals, test goals answered by +? plans that call subgoals
!start.
+!start <- !outer(X); report(outer(X)); ?computed(Y); report(computed(Y)); !pair(A, B); report(pair(A, B)).
+!outer(R) <- !inner(R).
+!inner(42).
+?computed(V) <- !inner(W); V = W + 1.
+!pair(1, Q) <- !inner(Q).
