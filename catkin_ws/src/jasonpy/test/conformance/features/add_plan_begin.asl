// .add_plan at the beginning shadows the program's plan; a plan given with a source keeps it
+!g <- report(program_plan).
!start.
+!start
   <- !g;
      .add_plan({+!g <- report(new_first)}, self, begin);
      !g;
      .add_plan({@fromx +!h <- report(h)}, xagent);
      .relevant_plans({+!h}, _, [L]);
      report(label(L));
      !h.
