// goal meta events of failing goals: failed then executing (has_failure_plan) with a -!g plan, failed and finished without
!f.
!k.

+!f <- a1; .fail(why).
-!f <- report(recovered).
+!k <- !sub.
+!sub <- .fail.

^!f[state(S)[reason(R)]] <- report(f(S, R)).
^!k[state(S)[reason(R)]] <- report(k(S, R)).
^!sub[state(S)[reason(R)]] <- report(sub(S, R)).
