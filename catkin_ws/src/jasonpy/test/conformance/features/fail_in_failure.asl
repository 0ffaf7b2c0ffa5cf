// a -!g plan that fails itself, and -!g plans reached through two levels
!a.
!b.
+!a <- .fail.
-!a <- report(a_handler); .fail.
+!b <- !c; report(b_continues).
+!c <- !d.
+!d <- .fail(code(7)).
-!c[code(C)] <- report(c_handler(C)).
