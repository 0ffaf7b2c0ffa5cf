// .type, .eval, .add_annot, .internal_action, .version, type tests over every kind of term
b(1).

!start.

+!start
   <- .findall(T, .type(3, T), T1);
      report(num(T1));
      .findall(T, .type(a, T), T2);
      report(atom(T2));
      .findall(T, .type(f(x)[k], T), T3);
      report(lit(T3));
      .findall(T, .type("s", T), T4);
      report(str(T4));
      .findall(T, .type([1], T), T5);
      report(list(T5));
      .findall(T, .type(_, T), T6);
      report(free(T6));
      if (.type(f(X), ground)) { report(wrong) } else { report(not_ground) };
      .eval(E1, b(1) & true);
      .eval(E2, b(2));
      report(eval(E1, E2));
      .add_annot(f(1), k(2), A1);
      .add_annot([g, h(1)], z, A2);
      report(annots(A1, A2));
      .version(V);
      if (.string(V)) { report(version_is_a_string) };
      report(done).
