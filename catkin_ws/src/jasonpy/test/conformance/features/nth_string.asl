// .nth over strings and with an index out of range; .member on strings is not a list
!start.
+!start
   <- .nth(1, "abc", C);
      report(c(C));
      .findall(I, .nth(I, [a, b, a], a), Is);
      report(is(Is));
      .nth(-1, [a], X);
      report(unreached(X)).
-!start[error(E)] <- report(failed(E)).
