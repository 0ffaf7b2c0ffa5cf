// .abolish with a pattern: every matching belief goes, one deletion event each
p(1). p(2). p(3). q(1).
!start.
+!start
   <- .abolish(p(X) & X > 5);
      report(after_bad_pattern);
      .abolish(p(_));
      .findall(X, p(X), Ps);
      report(ps(Ps));
      .abolish(q(1)[source(self)]);
      .count(q(_), N);
      report(q(N)).
-p(X) <- report(del_p(X)).
-q(X) <- report(del_q(X)).
-!start[error(E)] <- report(failed(E)).
