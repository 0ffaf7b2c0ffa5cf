// every math.* function of Jason's function library (results rounded where floats differ in the last digit)
!start.

+!start
   <- report(trig(math.round(math.sin(math.pi / 2) * 1000), math.round(math.cos(0) * 1000), math.round(math.tan(0))));
      report(inv(math.round(math.asin(1) * 1000), math.round(math.acos(1)), math.round(math.atan(1) * 1000)));
      report(consts(math.round(math.pi * 10000), math.round(math.e * 10000)));
      report(logs(math.log(1), math.round(math.log(math.e))));
      report(stats(math.average([1, 2, 3, 4]), math.mean([2, 4]), math.median([3, 1, 2]), math.median([4, 1, 3, 2])));
      report(sd(math.round(math.std_dev([2, 4, 4, 4, 5, 5, 7, 9]) * 1000)));
      report(mm(math.max(3, 7), math.min(3, 7), math.max([1, 9, 4]), math.min([5, 2, 8])));
      report(sum(math.sum([1, 2, 3])));
      report(round(math.round(2.5), math.round(-2.5), math.round(2.4)));
      report(fc(math.floor(-1.5), math.ceil(-1.5), math.abs(-3)));
      report(sq(math.sqrt(16)));
      X = math.random;
      if (X >= 0 & X < 1) { report(random_ok) };
      Y = math.random(10);
      if (Y >= 0 & Y < 10) { report(random10_ok) };
      T = system.time;
      if (T > 0) { report(time_ok) }.
