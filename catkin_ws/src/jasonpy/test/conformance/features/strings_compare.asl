// strings in triggers, contexts and sorting; string vs atom never unify
!g("hello").
!g(hello).
+!g(S) : .string(S) <- report(str(S)).
+!g(A) : .atom(A) <- report(atom(A)).
!h.
+!h <- if ("b" > "a" & "B" < "a") { report(ordered) }; .length("", L); report(empty(L)); if ("x" \== x) { report(differ) }.
