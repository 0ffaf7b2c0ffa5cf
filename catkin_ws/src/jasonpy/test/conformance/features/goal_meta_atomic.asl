// goal meta events of an [atomic] plan: selecting its subgoal event reports the goal dropped (Jason's removeAtomicEvent), other intentions wait
!a.
!b.
@at[atomic] +!a <- a1; !a2; a3.
+!a2 <- a4.
+!b <- b1; b2.
^!a[state(S)] <- report(a(S)).
^!a2[state(S)] <- report(a2(S)).
^!b[state(S)] <- report(b(S)).
