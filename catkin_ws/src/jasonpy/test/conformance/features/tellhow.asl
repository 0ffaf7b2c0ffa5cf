// tellHow, askHow and untellHow (plans are accepted, as Jason's default is)
@mine +!hello <- report(hello_from_mine).
+!run(N) <- !greet(N).
-!run(N) <- report(no_greet(N)).
