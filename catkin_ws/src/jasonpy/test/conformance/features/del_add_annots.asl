// -+ with annotations and sources; -+ on a belief that is not there; ++ and -- with new focus
!start.
+!start
   <- -+v(1)[k];
      -+v(2);
      .findall(X, v(X), L);
      report(vs(L));
      -+w(1);
      ++n(1);
      report(after_nf_add);
      --n(1);
      report(after_nf_del).
+v(X) <- report(v_added(X)).
-v(X) <- report(v_removed(X)).
+n(X) <- report(n_added(X)).
-n(X) <- report(n_removed(X)).
