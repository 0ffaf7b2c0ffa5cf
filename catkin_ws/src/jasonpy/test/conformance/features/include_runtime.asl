// .include at run time: the file's beliefs (with their events), plans and goals join the agent
!start.
+!start <- report(before); .include("include_runtime.inc"); report(after); ?extra(X); report(extra(X)).
+extra(X) <- report(extra_event(X)).
