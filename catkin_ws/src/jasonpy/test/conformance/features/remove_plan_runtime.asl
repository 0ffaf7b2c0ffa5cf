// plans added and removed at run time: a removed plan's goal has no plan any more; re-adding it works
!start.
+!start
   <- .add_plan({@tmp +!g <- report(tmp_plan)});
      !g;
      .remove_plan(tmp);
      !g;
      report(unreached).
-!start[error(E)] <- report(failed(E)); .add_plan("@tmp2 +!g <- report(again)."); !g.
