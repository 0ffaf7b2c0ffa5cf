b(1).
+!from_inc <- report(from_included_file).
