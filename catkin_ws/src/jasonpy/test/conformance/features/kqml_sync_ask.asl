// synchronous askOne / askAll answered from the inbox; an answer that does not unify fails the plan
!start.

+!start
   <- .send(bob, askOne, price(apple, P), A1);
      report(one(A1));
      .send(bob, askAll, price(Fruit, Cost), A2);
      report(all(A2));
      .send(carol, askOne, price(pear, 3), price(pear, 4));
      report(never).

-!start[error(E)] <- report(failed(E)).
