// messages to self and to others are only written out by this harness (nothing comes back)
!start.
+!start
   <- .my_name(Me);
      .send(Me, tell, hello);
      .send(bob, achieve, go(1));
      .broadcast(untell, old(2));
      .send(bob, tellHow, "+!x <- y.");
      .send(bob, askHow, "+!x");
      report(done).
+hello <- report(got_hello).
