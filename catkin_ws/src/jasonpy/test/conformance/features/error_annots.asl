// the annotations of a failure event: error and code_line, for several causes, in one -!G[...] plan
!g1.
!g2.
!g3.
!g4.

+!g1 <- .nth(5, [a], x).
+!g2 <- ?missing(1).
+!g3 <- X = 1; X = 2.
+!g4 <- .fail(my_reason).

-!G[error(E), code_line(L)] <- report(failed(G, E, L)).
