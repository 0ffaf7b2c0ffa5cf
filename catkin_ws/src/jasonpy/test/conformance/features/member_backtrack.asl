// .member backtracking in contexts, rules and test goals with a condition on the element
big(X) :- .member(X, [1, 5, 9]) & X > 4.
!start.
+!start : .member(X, [1, 2, 3]) & X > 1 <- report(first_gt1(X)); ?big(B); report(big(B)); .findall(Y, big(Y), Ys); report(bigs(Ys)).
