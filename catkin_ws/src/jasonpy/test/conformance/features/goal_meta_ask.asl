// goal meta events of a synchronous ask: waiting (waiting_ask), then executing (ask_answer("mid")) when the answer comes
!ask.

+!ask <- .send(bob, askOne, price(apple, P), A); report(got(A)).

^!ask[state(S)[reason(R)]] <- report(ask(S, R)).
