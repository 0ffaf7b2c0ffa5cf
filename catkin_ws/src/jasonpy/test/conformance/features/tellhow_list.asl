// tellHow with a list of plan strings, then untellHow of a list of labels
+!use <- !p1; !p2.
-!use <- report(use_failed).
