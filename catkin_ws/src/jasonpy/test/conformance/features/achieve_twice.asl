// the same goal achieved twice from outside: two intentions; the same initial goal twice
!g(0).
!g(0).
+!g(N) <- report(g(N)).
+!h(N)[source(S)] <- report(h(N, S)); report(h_again(N)).
