// goal meta events of a goal achieved by another agent (source(bob) in the meta event), with an unachieve that comes while it runs
+!g(N) <- a(N); b(N); c(N).
^!g(N)[state(S)[reason(R)],source(Src)] <- report(g(N, S, R, Src)).
