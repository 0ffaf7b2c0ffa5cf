// relational operators over numbers, strings, atoms, lists and structures
!start.
+!start
   <- if ("abc" < "abd") { report(str_lt) };
      if (b > a) { report(atom_gt) };
      if ([1, 2] < [1, 3]) { report(list_lt) };
      if (f(1) \== f(2)) { report(struct_ne) };
      if (f(X) \== f(Y)) { report(vars_ne) };
      if (1 == 1.0) { report(int_float_eq) };
      if (3 >= 3 & 2 <= 3) { report(ge_le) };
      if (not (a == "a")) { report(atom_not_string) };
      if (10 > 9.5) { report(mixed_gt) }.
