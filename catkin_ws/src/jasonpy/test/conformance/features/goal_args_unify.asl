// trigger unification: structures, lists, strings and numbers in goal arguments, repeated variables
!t(f(1), [a, b], "s", 2.0).
!same(x, x).
!same(x, y).
+!t(f(N), [H | T], S, 2) <- report(t(N, H, T, S)).
+!same(A, A) <- report(same(A)).
+!same(A, B) <- report(different(A, B)).
