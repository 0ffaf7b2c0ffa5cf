// rules with recursion and arithmetic (fibonacci), rules calling .findall and .length
fib(0, 0).
fib(1, 1).
fib(N, F) :- N > 1 & fib(N - 1, A) & fib(N - 2, B) & F = A + B.
item(a). item(b). item(c).
n_items(N) :- .findall(X, item(X), L) & .length(L, N).
!start.
+!start <- ?fib(10, F); report(fib(F)); ?n_items(N); report(items(N)).
