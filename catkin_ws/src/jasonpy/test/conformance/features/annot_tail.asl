// annotation tails p[a|T]: in contexts, test goals, unification, triggers and belief additions
p(1)[a,b,c].
p(2)[a].
q[x,y].
!run.

+!run <- ?p(1)[a|T1]; report(t1(T1));
         ?p(2)[a|T2]; report(t2(T2));
         X = p(3)[b,c,d]; X = p(3)[c|T3]; report(t3(T3));
         Y = r[k|T4]; Y = r[k,m]; report(t4(T4));
         .findall(pr(N,T), p(N)[a|T], L); report(all(L));
         L2 = [z,w]; +s[n|L2]; ?s[|T5]; report(t5(T5));
         !g[u,v];
         !h;
         if (q[|T6]) { report(t6(T6)) };
         Z = t[a|T7]; T7 = [b]; report(z(Z)).

+!g[u|T] <- report(g(T)).
+!h : p(1)[b|T] <- report(h(T)).
