// variables with annotations: generic failure plans, trigger patterns G[source(S)], bodies !G
!run.

+!run <- !!go(1); !!go(2); G = hello[k]; !G; !bad(3).

+!go(N)[source(S)] <- report(go(N, S)).
+!hello[k] <- report(hello_with_k).
-!G[error(E)] <- report(failure(G, E)).
