extra(5).
!from_inc.
+!from_inc <- report(inc_goal).
