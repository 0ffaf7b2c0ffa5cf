// internal actions in contexts bind variables for the body: .length, .nth, .concat, .term2string
items([a, b, c]).
!start.
+!start : items(L) & .length(L, N) & .nth(1, L, Second) & .concat("n=", N, S) <- report(ctx(N, Second, S)).
