// annotation tails in belief triggers, rules, failure plans, tail against tail, and printed unbound
cnt(0).
r(X)[k|T] :- cnt(X).
!run.

+!run <- +b(1)[u,w]; +b(2)[w];
         ?r(N)[k|R]; report(rule(N, R));
         A = m[x|T1]; B = m[y|T2]; A = B; report(tt(A, B));
         C = n[a,b]; C = n[a|T3]; C = n[|T4]; report(ab(T3, T4));
         F = f[a,b|T8]; F = f[b|T9]; G = g[a,b|T10]; G = g[a|T11]; report(fg(T9, T11));
         D = o[c|T5]; report(d(D));
         .findall(V, b(V)[w|_], Vs); report(vs(Vs));
         E = e[s|T6]; E = e[s]; report(e(T6));
         !fails.

+b(N)[u|T] <- report(bu(N, T)).
+b(N)[source(S)|T] <- report(bs(N, S, T)).
+!fails <- .fail(why).
-!fails[error(E)|Rest] <- .member(code_line(L), Rest); .length(Rest, N); report(failed(E, L, N)).
