// more than 12 namespaces: Jason's ConcurrentHashMap of them resized once (14 with default and kqml) and twice (26), iterated in the order its transfer leaves (not insertion order within a bin); .namespace and a variable-namespace query in that order; 12 properties of one namespace (a java.util.HashMap, not resized)
dog::b(1). duck::b(2). moth::b(3). hare::b(4). lark::b(5). cat::b(6).
jay::b(7). pony::b(8). gnu::b(9). newt::b(10). zebra::b(11). slug::b(12).
!go.
+!go <- .findall(N, .namespace(N), L1); report(first(L1));
  .findall(N1, N1::b(_), Q1); report(query(Q1));
  +pig::b(13); +yak::b(14); +hen::b(15); +goat::b(16); +crab::b(17); +quail::b(18);
  +ibis::b(19); +eel::b(20); +rat::b(21); +kiwi::b(22); +mule::b(23); +deer::b(24);
  .findall(N2, .namespace(N2), L2); report(then(L2));
  .findall(N3, N3::b(_), Q2); report(query(Q2));
  for (.member(K, [colour, size, owner, floor, room, door, key, lamp, desk, chair, shelf, phone])) {
    .namespace_set_prop(dog, K, 1) };
  .findall(K2, .namespace_get_prop(dog, K2), KL); report(props(KL)).
