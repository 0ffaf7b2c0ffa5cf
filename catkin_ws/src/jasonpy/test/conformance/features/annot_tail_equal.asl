// == and \== do not look at annotation tails (b[y|T] == b[y]), but variables elsewhere stay apart
!run.
+!run <- if (b[y|T1] == b[y|T2]) { report(same_named) } else { report(differ_named) };
         if (b[y|T1] == b[y|T1]) { report(same_one) } else { report(differ_one) };
         if (b[y|T1] == b[y]) { report(same_none) } else { report(differ_none) };
         if (f(_) == f(_)) { report(same_us) } else { report(differ_us) };
         if (f(T1) == f(T2)) { report(same_args) } else { report(differ_args) }.
