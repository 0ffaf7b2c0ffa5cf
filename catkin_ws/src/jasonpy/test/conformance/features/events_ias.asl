// .signal makes an external event; .drop_event removes a pending goal event; .done ends a goal
!start.

+!start
   <- .signal({+alarm(3)});
      report(signalled);
      !!later(1);
      .drop_event(later(_));
      !!later(2);
      !g;
      report(after_g);
      .findall(X, .desire(later(X)), L);
      report(desires(L)).

+alarm(N)[source(S)] <- report(alarm(N, S)).
+!later(N) <- report(later(N)).
+!g <- report(g1); .done; report(g2).
