// signal through the KQML plans (a user kqml_received plan for another performative turns the shortcut off)
+!kqml_received(S, askHow, C, M) <- report(no_askhow).
+alarm(L)[source(S)] <- report(alarm(L, S)).
