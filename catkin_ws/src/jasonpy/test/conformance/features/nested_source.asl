// a tell whose content already names a source: the sender becomes the source, annotated with the old ones
+b(X)[source(S)] <- report(b(X, S)).
!check.
+!check <- .wait(b(2)); .findall(A, b(2)[A], As); report(annots(As)); .findall(S, b(2)[source(S)], Ss); report(sources(Ss)).
