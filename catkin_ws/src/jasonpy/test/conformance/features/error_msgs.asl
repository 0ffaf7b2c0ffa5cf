// error_msg texts of common failures
!g1.
!g2.

+!g1 <- !nosuchplan.
+!g2 <- ?missing(1).

-!G[error(E), error_msg(M)] <- report(failed(G, E, M)).
