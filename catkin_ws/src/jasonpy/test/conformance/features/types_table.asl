// the type tests over one term of each kind
!start.
+!start
   <- for ( .member(T, [1, 2.5, a, "s", f(x), [], [1], ~n, a[k]]) ) {
         .findall(K, (K = number & .number(T)) | (K = atom & .atom(T)) | (K = string & .string(T))
                    | (K = list & .list(T)) | (K = structure & .structure(T)) | (K = literal & .literal(T))
                    | (K = ground & .ground(T)), Ks);
         report(t(T, Ks))
      };
      if (not .ground(f(_))) { report(not_ground) }.
