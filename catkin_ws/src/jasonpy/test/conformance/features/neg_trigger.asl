// +~b and -~b plans for mental notes, and a goal with a strongly negated argument
!start.
+!start <- +~ok(1); -~ok(1); !check(~ok(2)).
+~ok(N) <- report(neg_added(N)).
-~ok(N) <- report(neg_removed(N)).
+!check(~ok(N)) <- report(check_neg(N)).
