// several percepts appearing and disappearing over cycles, with relevant plans for some only
+light(S) <- report(light(S)).
-light(S) <- report(no_light(S)).
+noise(N) : N > 3 <- report(loud(N)).
