// twenty percepts of mixed terms at once (the HashSet grows past 16 buckets), then half of them go
+p(X) <- report(add(X)).
-p(X) <- report(del(X)).
