// .suspend / .resume of another intention by its goal, .suspended, and a self-suspension resumed later
!worker(1).
!boss.

+!worker(N) : N < 12 <- report(work(N)); !worker(N + 1).
+!worker(N).

+!boss
   <- report(boss_start);
      .suspend(worker(_));
      report(suspended);
      if (.suspended(worker(_), _)) { report(is_suspended) };
      report(boss_pause1);
      report(boss_pause2);
      .resume(worker(_));
      report(resumed).
