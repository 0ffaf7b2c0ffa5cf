// the string library: .concat with numbers, .length, .substring, case, .string, .atom, .term2string
!start.

+!start
   <- .concat("a", 1, "b", 2.5, S1);
      report(s1(S1));
      .concat("x", foo(1), S2);
      report(s2(S2));
      .length("hello", L);
      report(len(L));
      .substring("ll", "hello", P);
      report(pos(P));
      .substring(Sub, "abc", 1);
      report(sub1(Sub));
      .substring(Sub2, "abcdef", 1, 4);
      report(sub2(Sub2));
      .upper_case("Hello", U);
      .lower_case("Hello", Lo);
      report(cases(U, Lo));
      if (.string("x")) { report(is_string) };
      if (not .string(x)) { report(atom_not_string) };
      if (.atom(x)) { report(is_atom) };
      if (not .atom("x")) { report(string_not_atom) };
      .term2string(f(X, "s", 1.5), T1);
      report(t1(T1));
      .term2string(T2, "g(a,[1,2])");
      report(t2(T2));
      .string(S3);
      report(unreached(S3)).

-!start[error(E)] <- report(failed(E)).
