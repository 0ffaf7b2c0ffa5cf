// synchronous asks with a (long) timeout answered in time, and to a list of receivers
!start.
+!start
   <- .send(bob, askOne, v(X), A, 100000);
      report(a(A));
      .send([bob, carol], askOne, w(Y), Ws);
      report(ws(Ws)).
