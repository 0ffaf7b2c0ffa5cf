// annotation tails through internal actions and operators: =.., .add_annot, .term2string, sorting, == and \==
b(1)[x,y].
!run.

+!run <- X = p[a|T]; X =.. L; report(univ(L));
         ?b(1)[x|R]; .add_annot(q, R, Q); report(added(Q));
         .term2string(s[k|R], S); report(str(S));
         .sort([c[z], c[a|R]], Srt); report(sorted(Srt));
         if (b(1)[y|_] == b(1)[y|_]) { report(same) } else { report(differ) };
         .findall(A, b(1)[A|_], As); report(as(As));
         .length(R, N); report(len(N)).
