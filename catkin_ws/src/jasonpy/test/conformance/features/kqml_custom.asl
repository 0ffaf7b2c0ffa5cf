// a user +!kqml_received plan: every tell and achieve now goes through kqml_received
+!kqml_received(S, tell, C, M) <- report(got_tell(S, C)).
+!kqml_received(S, achieve, go(X), M) <- report(refused_go(S, X)).
+b(X) <- report(belief(X)).
+!go(X) <- report(going(X)).
