// achieve with a list of goals: each one a new intention, in order; tell with a list mixing non-literals
+!a(N)[source(S)] <- report(a(N, S)).
+x(V)[source(S)] <- report(x(V, S)).
