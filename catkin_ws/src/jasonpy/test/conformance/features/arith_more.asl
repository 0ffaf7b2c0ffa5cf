// integer and float arithmetic: division, div/mod signs, powers, precedence, unary minus
!start.
+!start
   <- report(d(10 / 4, 10 div 4, -10 div 4, 10 mod -3, -10 mod 3));
      report(p(2 ** 0.5 * 2 ** 0.5, 2 ** -1, (-2) ** 3));
      report(prec(1 + 2 * 3 - 4 / 2, (1 + 2) * 3, -(2 + 3), - 2 * 3));
      X = 7;
      report(v(X * X - X, X mod 4 + X div 4));
      report(big(1000000 * 1000000, 0.1 + 0.2, 1 / 3)).
