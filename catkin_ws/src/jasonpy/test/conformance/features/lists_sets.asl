// .union .intersection .difference with duplicates and unsorted input; .sort of nested terms; .min/.max of strings
!start.

+!start
   <- .union([c, a, a], [b, a], U);
      report(union(U));
      .intersection([3, 1, 3, 2], [3, 3, 2], I);
      report(inter(I));
      .difference([c, b, a, b], [b], D);
      report(diff(D));
      .sort([f(2, a), f(1, b), f(1, a), g(0), f(1)], S);
      report(sorted(S));
      .sort(["b", "a", "B"], S2);
      report(sorted_str(S2));
      .min(["pear", "apple"], Mn);
      .max([1, 2.5, 2], Mx);
      report(minmax(Mn, Mx));
      .setof(X, .member(X, [3, 1, 3, 2]), Set);
      report(setof(Set)).
