// a priority queue polled in order (Java's heap order in between), map defaults, set copies stay apart
!start.
+!start
   <- .queue.create(Q, priority);
      .queue.add_all(Q, [5, 3, 8, 1, 9, 2]);
      report(heap(Q));
      .queue.remove(Q, A); .queue.remove(Q, B);
      report(polled(A, B, Q));
      .queue.copy(Q, Q2); .queue.clear(Q);
      report(copy(Q2, Q));
      .map.create(M);
      .map.get(M, none, V, default_value);
      report(v(V));
      .map.put(M, k, 1); .map.put(M, k, 2);
      .map.copy(M, M2); .map.clear(M);
      report(maps(M, M2));
      .set.create(S); .set.add_all(S, [3, 1, 2]);
      .set.copy(S, S2); .set.clear(S); .set.add(S, x);
      .set.intersection(S2, [2, 3, 4]);
      report(sets(S, S2));
      .set.create(S3); .set.add_all(S3, [a, b, c]); .set.difference(S3, [b]);
      .set.to_list(S3, L3);
      report(diff(L3));
      if (.map.remove(M2, nokey, _)) { report(no) } else { report(no_key) }.
