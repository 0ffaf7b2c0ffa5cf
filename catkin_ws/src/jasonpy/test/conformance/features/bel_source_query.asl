// querying beliefs by source: self, percept and another agent
b(1).
+!ask <- .findall(s(V, S), b(V)[source(S)], L); report(sources(L)); ?b(X)[source(percept)]; report(percept_b(X)).
