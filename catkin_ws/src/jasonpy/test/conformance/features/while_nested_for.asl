// a for inside a while inside an if: the loops keep their own bindings
n(0).
!start.
+!start
   <- if (n(0)) {
         while (n(K) & K < 2) {
            for (.member(M, [x, y])) { report(k(K, M)) };
            -+n(K + 1)
         }
      };
      ?n(Final);
      report(final(Final)).
