// .set.*, .map.* and .queue.*: collections changed in place, printed as Jason prints them
!start.
+!start
   <- .set.create(S); .set.add(S, b); .set.add(S, a); .set.add(S, b); report(set(S));
      .set.add_all(S, [c, a]); .length(S, N); report(n(N));
      .set.to_list(S, L); report(l(L));
      .findall(X, .member(X, S), Ms); report(ms(Ms));
      .set.remove(S, a); report(set2(S));
      .set.create(S2); .set.add_all(S2, [z, y]); report(s2(S2));
      .set.union(S, S2); report(u(S));
      .map.create(M); .map.put(M, k1, 10); .map.put(M, a, f(x)); report(map(M));
      .map.get(M, k1, V); report(v(V));
      .map.key(M, K); report(key(K));
      .findall(K2, .map.key(M, K2), Ks); report(ks(Ks));
      .findall(V2, .map.value(M, V2), Vs); report(vs(Vs));
      .map.remove(M, k1, R); report(rem(R, M));
      .queue.create(Q); .queue.add(Q, 3); .queue.add(Q, 1); report(q(Q));
      .queue.head(Q, H); report(h(H)); .queue.remove(Q, H2); report(h2(H2, Q));
      .queue.create(PQ, priority); .queue.add(PQ, 3); .queue.add(PQ, 1); .queue.add(PQ, 2); report(pq(PQ));
      .queue.to_list(PQ, PL); report(pl(PL)).
