// a failing test goal with and without a -? plan, and a +? plan that itself fails
!a.
!b.
!c.
+!a <- ?nothing(1); report(a_unreached).
-!a[error(E)] <- report(a_failed(E)).
+!b <- ?q(1); report(b_unreached).
+?q(X) <- .fail.
-!b[error(E)] <- report(b_failed(E)).
+!c <- ?r(1); report(c_unreached).
-?r(X) <- report(minus_test(X)).
