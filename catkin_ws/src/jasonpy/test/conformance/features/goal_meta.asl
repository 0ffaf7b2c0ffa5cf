// goal meta events ^!g[state(S)]: pending, executing, achieved, finished, with reasons; a subgoal's states
!g(1).

+!g(X) <- a1; !h; a2.
+!h <- a3.

^!g(X)[state(S)[reason(R)]] <- report(g(X, S, R)).
^!h[state(S)] <- report(h(S)).
