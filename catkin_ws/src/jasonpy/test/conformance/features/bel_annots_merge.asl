// adding a belief again with other annotations merges them; deleting some annotations keeps the belief
!start.

+!start
   <- +b(1)[x];
      +b(1)[y];
      .findall(A, b(1)[A], As);
      report(annots(As));
      -b(1)[x];
      .findall(A, b(1)[A], As2);
      report(after_del(As2));
      -b(1)[source(self)];
      if (not b(1)) { report(gone) }.

+b(V)[A] <- report(added(V, A)).
