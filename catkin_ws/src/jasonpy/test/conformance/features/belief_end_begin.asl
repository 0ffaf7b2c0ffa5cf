// +< and +> place beliefs first and last; queries answer in belief-base order
q(2).
!start.
+!start <- +>q(3); +<q(1); +q(0); .findall(X, q(X), L); report(order(L)); ?q(F); report(first(F)).
