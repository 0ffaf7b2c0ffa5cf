// goal meta events when intentions are suspended, resumed, dropped and wait (.suspend, .resume, .drop_intention, .wait for an event)
!w.
!s.
!d.

+!w <- .wait({+never}); report(waited).
+!s <- .suspend; report(resumed_s).
+!d <- a1; .resume(s); .drop_intention(w); a2.

^!w[state(S)[reason(R)]] <- report(w(S, R)).
^!s[state(S)[reason(R)]] <- report(s(S, R)).
^!d[state(S)] : S \== waiting & S \== executing <- report(d(S)).
