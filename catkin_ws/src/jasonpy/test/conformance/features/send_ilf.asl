// every performative written out: tell, untell, achieve, unachieve, askOne, askAll, tellHow, askHow, untellHow, signal
!start.
+!start
   <- .send(bob, tell, t(1));
      .send(bob, untell, t(1));
      .send(bob, achieve, g(1));
      .send(bob, unachieve, g(1));
      .send(bob, askOne, q(X));
      .send(bob, askAll, q(Y));
      .send(bob, tellHow, "+!p <- a.");
      .send(bob, askHow, "+!p");
      .send(bob, untellHow, p1);
      .send(bob, signal, s(1));
      .broadcast(achieve, all(1));
      report(sent).
