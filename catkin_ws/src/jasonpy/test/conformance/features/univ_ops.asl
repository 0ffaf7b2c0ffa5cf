// =.. taking terms apart and building them, with annotations and strong negation
!start.
+!start
   <- p(1, a)[k] =.. L1;
      report(l1(L1));
      ~q(2) =.. L2;
      report(l2(L2));
      T =.. [f, [x, y], []];
      report(t(T));
      T2 =.. [g, [], [n(1)]];
      report(t2(T2));
      atom =.. L3;
      report(l3(L3));
      !more.
+!more
   <- L = [default, ~r, [1], []];
      T =.. L;
      if (T = ~r(1)) { report(built_neg) }.
