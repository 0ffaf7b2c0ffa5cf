// the signal performative: an external event marked signal, with the sender as source
+alarm(L)[source(S)] <- report(alarm(L, S)).
+b(X) <- report(b(X)).
