// when .wait resumes: on a percept, on a goal posted by another intention, on a belief that comes and goes
!w1.
!w2.
!w3.
+!w1 <- .wait(door(open)); report(w1_door).
+!w2 <- .wait({+!ring(N)}); report(w2_ring(N)).
+!w3 <- .wait(flag); report(w3_flag).
+!ring(N) <- report(ring(N)).
+door(S) <- report(door(S)); !!ring(S); +flag; -flag.
