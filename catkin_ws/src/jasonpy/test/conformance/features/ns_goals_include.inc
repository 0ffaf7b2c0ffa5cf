c(1).
+!inc_goal <- report(from_include).
