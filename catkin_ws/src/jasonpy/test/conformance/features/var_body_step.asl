// a plan-body step held in a variable: an action, an internal action, a goal in a variable
!start.
+!start
   <- A = report(from_var);
      A;
      I = .concat("a", "b", S);
      I;
      report(ia_bound(S));
      G = sub(7);
      !G;
      !!G.
+!sub(N) <- report(sub(N)).
