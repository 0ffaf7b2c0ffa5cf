// random and clock actions checked by type and range only
!start.
+!start
   <- .random(R);
      if (R >= 0 & R < 1) { report(random_ok) };
      .random([only], O);
      report(one(O));
      .shuffle([z], S);
      report(shuffled(S));
      .time(H, M, Sec);
      if (H >= 0 & H < 24 & M >= 0 & M < 60) { report(time_ok) };
      .date(Y, Mo, D);
      if (Y > 2000 & D >= 1) { report(date_ok) };
      .nano_time(N);
      if (N > 0) { report(nano_ok) };
      .set_random_seed(3);
      report(seeded).
