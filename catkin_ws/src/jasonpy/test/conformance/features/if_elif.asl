// if / elif / else chains, conditions binding variables for the branch, nested if, empty branches
v(3).

!start.

+!start
   <- for ( .member(N, [1, 5, 10]) ) {
         if (N < 3) { report(small(N)) }
         elif (N < 7) { report(medium(N)) }
         else { report(large(N)) }
      };
      if (v(X) & X > 2) { report(bound(X)) };
      if (v(Y) & Y > 5) { report(never(Y)) } else { report(else_branch) };
      if (true) {
         if (false) { report(no) } else { report(nested_else) }
      };
      if (v(3)) { } else { report(no) };
      report(end).
