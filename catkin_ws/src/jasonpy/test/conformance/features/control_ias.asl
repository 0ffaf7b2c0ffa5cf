// .foreach, .loop and .if_then_else called by name behave as for, while and if
c(0).
!start.
+!start
   <- .foreach(.member(X, [a, b]), { report(fe(X)) });
      .loop(c(N) & N < 2, { report(loop(N)); -+c(N + 1) });
      .if_then_else(c(2), { report(then_branch) }, { report(else_branch) });
      .if_then_else(c(5), { report(never) });
      for ( .member(Y, [p]) ) { report(each(Y)) };
      report(end).
