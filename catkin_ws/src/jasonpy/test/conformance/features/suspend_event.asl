// .suspend of a goal still an event (not yet planned): it waits (Jason's PE) until .resume; then it runs
!b.
!c.
!d.

+!b <- .suspend(c); report(b1); report(b2); .resume(c); report(b3).
+!c <- report(c_ran).
+!d <- report(d_ran).
