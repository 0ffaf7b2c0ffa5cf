// printing never fails the plan: .print, .println, .printf, .puts, .print_unifier, .list_plans, .list_rules, .log
r(X) :- X > 1.
!start.
+!start
   <- X = 5;
      .print("a", 1, f(X));
      .println("b");
      .printf("%s and %s", "x", 2);
      .puts("value #{X}");
      .print_unifier;
      .list_plans;
      .list_rules;
      report(printed).
