// plan selection: the first applicable plan in source order, contexts with rules, not, strong negation
hot :- temp(T) & T > 30.
temp(35).
~raining.
!go(1).
!go(2).
!go(3).
+!go(1) : hot & not ~raining <- report(no).
+!go(1) : hot & ~raining <- report(hot_dry).
+!go(2) : temp(T) & T < 0 <- report(cold).
+!go(2) : .member(X, [a, b]) & X == b <- report(member(X)).
+!go(N) <- report(default(N)).
