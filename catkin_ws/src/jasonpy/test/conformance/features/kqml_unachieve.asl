// incoming unachieve drops the desire (and the intention) started by an earlier achieve
+!work(N) <- report(working(N)); !work(N + 1).
-!work(N) <- report(never).
