// .count and .length as arithmetic functions, inside expressions, contexts and rules
b(1). b(2). b(3). c(x).
many :- .count(b(_)) > 2.

!start.

+!start
   <- N = .count(b(_));
      report(n(N));
      report(plus(.count(b(X)) + 10));
      report(len(.length([a, b]) * 2, .length("abc")));
      if (many) { report(many) };
      !ctx;
      +b(4);
      report(after_add(.count(b(_)))).

+!ctx : .count(c(_)) == 1 <- report(one_c).
