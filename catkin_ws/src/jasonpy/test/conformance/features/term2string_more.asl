// .term2string over strings, lists, expressions; text that is not a term becomes an atom
!start.
+!start
   <- .term2string("q", S1);
      report(s1(S1));
      .term2string([1, "a", b], S2);
      report(s2(S2));
      .term2string(T, "1 + 2");
      report(t(T));
      .term2string(A, "not a term (");
      if (.atom(A)) { report(atom_made) };
      if (.term2string(f(1), "f(1)")) { report(check_true) };
      if (not .term2string(f(1), "f(2)")) { report(check_false) }.
