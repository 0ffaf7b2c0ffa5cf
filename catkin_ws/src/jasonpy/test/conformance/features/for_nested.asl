// for over beliefs and nested for loops; variables of the loop are unbound after it
p(1). p(2). p(3).

!start.

+!start
   <- for ( p(X) ) { report(p(X)) };
      for ( p(A) & A > 1 ) {
         for ( .member(B, [x, y]) ) { report(pair(A, B)) }
      };
      for ( p(99) ) { report(never) };
      report(after(X)).
