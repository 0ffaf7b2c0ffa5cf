// incoming askOne about beliefs with sources and annotations: what the answer keeps
b(1)[mood(happy)].
c(2)[source(alice)].

+!told <- report(told).
