// incoming askOne/askAll answered from beliefs, rules, +? plans and with untell when nothing answers
val(1).
val(2).
double(X, Y) :- val(X) & Y = X * 2.
+?computed(X) <- X = 42.
