// { include("file") } brings in the beliefs and plans of another file, in place
b(0).
{ include("include_directive.inc") }
!start.
+!start <- ?b(X); report(first_b(X)); .findall(Y, b(Y), L); report(bs(L)); !from_inc.
