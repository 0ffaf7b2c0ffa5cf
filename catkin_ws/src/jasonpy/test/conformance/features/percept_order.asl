// percepts arriving and leaving together: events in the order of Jason's HashSets, not of the line
+a(X) <- report(add_a(X)).
+b(X) <- report(add_b(X)).
+c <- report(add_c).
+zeta("s") <- report(add_zeta).
-a(X) <- report(del_a(X)).
-b(X) <- report(del_b(X)).
-c <- report(del_c).
