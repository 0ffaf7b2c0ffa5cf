// an incoming askOne answered with untell when nothing answers, and askAll with an empty list
p(1).
