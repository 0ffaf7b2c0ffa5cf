// .intention and .current_intention: ids, states, the plans on the stack
!start.
!other.
+!other <- .wait({+never}).
+!start <- X = 1; !sub(X).
+!sub(Y)
   <- .intention(Id, State, Stack, current);
      report(cur(Id, State));
      .length(Stack, N);
      report(n(N));
      Stack = [im(L, T, B, U) | _];
      report(top(L, T));
      .findall(I, .intention(I, _), All);
      report(all(All));
      .findall(I, .intention(I, running), Running);
      report(running(Running));
      .current_intention(CI);
      CI = intention(CId, _);
      report(ci(CId)).
