// percepts with annotations: the annotation stays, source(percept) is added; changing only an annotation
+temp(T)[unit(U)] <- report(temp(T, U)).
-temp(T) <- report(temp_gone(T)).
+door(S)[source(percept)] <- report(door(S)).
