// .replace with a regular expression, .puts interpolation into a string, .substring occurrences
!start.

+!start
   <- .replace("a-b-c", "-", "+", R1);
      report(r1(R1));
      .replace("x1y22z", "[0-9]+", "#", R2);
      report(r2(R2));
      X = 42;
      .puts("X is #{X}, twice #{X*2}", P);
      report(puts(P));
      .findall(I, .substring("a", "banana", I), Is);
      report(occ(Is));
      .findall(s(I, J), .substring("an", "banana", I, J), IJs);
      report(occ2(IJs));
      .concat(abc, 'Quoted', S);
      report(cat(S));
      .upper_case(foo(x), U);
      report(up(U)).
