// list actions at their edges: .delete by index and by term, .nth backwards, .suffix, .sublist enumerated
!start.

+!start
   <- .delete(1, [a, b, c], D1);
      report(del_index(D1));
      .delete(f(_), [f(1), g, f(2)], D2);
      report(del_pattern(D2));
      .delete("b", "abcb", D3);
      report(del_string(D3));
      .findall(S, .suffix(S, [1, 2, 3]), Ss);
      report(suffixes(Ss));
      .findall(S, .sublist(S, [a, b, c]), Subs);
      report(sublists(Subs));
      .nth(N, [x, y, z], z);
      report(nth_of_z(N));
      .reverse("abc", R);
      report(rev_string(R));
      .concat([a], [b], L2);
      .concat(L2, [c], L3);
      report(cat(L3));
      .length([], Z);
      report(empty_len(Z)).
