// Default plans for incoming KQML performatives (Jason's kqmlPlans.asl behaviour, same steps
// per plan so that message handling costs the same number of cycles). Written for this
// interpreter: the askOne/askAll belief lookup is an internal action. `NS::Content` takes content
// of any namespace (NS bound to it, Content without it), as Jason's own plans do.

@kqmlReceivedTellStructure[atomic]
+!kqml_received(Sender, tell, NS::Content, _)
   :  .literal(Content) & .ground(Content) & not .list(Content) &
      .add_nested_source(Content, Sender, CA)
   <- ++NS::CA.

@kqmlReceivedTellList
+!kqml_received(Sender, tell, Content, _) : .list(Content)
   <- !add_all_kqml_received(Sender, Content).

@kqmlReceivedTellList1
+!add_all_kqml_received(_, []).

@kqmlReceivedTellList2
+!add_all_kqml_received(Sender, [NS::H|T]) : .literal(H) & .ground(H)
   <- .add_nested_source(H, Sender, CA);
      ++NS::CA;
      !add_all_kqml_received(Sender, T).

@kqmlReceivedTellList3
+!add_all_kqml_received(Sender, [_|T])
   <- !add_all_kqml_received(Sender, T).

@kqmlReceivedUnTell[atomic]
+!kqml_received(Sender, untell, NS::Content, _) : .add_nested_source(Content, Sender, CA)
   <- --NS::CA.

@kqmlReceivedAchieve
+!kqml_received(Sender, achieve, NS::Content, _)
   :  not .list(Content) & .add_nested_source(Content, Sender, CA)
   <- !!NS::CA.

@kqmlReceivedAchieveList
+!kqml_received(Sender, achieve, Content, _) : .list(Content)
   <- !add_all_kqml_achieve(Sender, Content).

@kqmlReceivedAchieveList1
+!add_all_kqml_achieve(_, []).

@kqmlReceivedAchieveList2
+!add_all_kqml_achieve(Sender, [NS::H|T])
   <- .add_nested_source(H, Sender, CA);
      !!NS::CA;
      !add_all_kqml_achieve(Sender, T).

@kqmlReceivedUnAchieve[atomic]
+!kqml_received(_, unachieve, NS::Content, _)
   <- .drop_desire(NS::Content).

@kqmlReceivedAskOne1d
+!kqml_received(Sender, askOne, NS::Content, MsgId) : .kqml_bel_no_source_self(NS::Content, Ans)
   <- .send(Sender, tell, NS::Ans, MsgId).

@kqmlReceivedAskOne1c
+!kqml_received(Sender, askOne, NS::Content, MsgId)
   <- .add_nested_source(Content, Sender, CA);
      ?NS::CA;
      .remove_source_annot(CA, CA2);
      .send(Sender, tell, NS::CA2, MsgId).

@kqmlReceivedAskOne2
-!kqml_received(Sender, askOne, NS::Content, MsgId)[error(test_goal_failed)]
   <- .send(Sender, untell, NS::Content, MsgId).

@kqmlReceivedAskAll2
+!kqml_received(Sender, askAll, NS::Content, MsgId)
   <- .findall(NS::Ans, .kqml_bel_no_source_self(NS::Content, Ans), List);
      .send(Sender, tell, List, MsgId).

@kqmlReceivedTellHow
+!kqml_received(Sender, tellHow, Content, _)
   <- .remove_source_annot(Content, ContentAn);
      .add_plan(ContentAn, Sender).

@kqmlReceivedUnTellHow
+!kqml_received(Sender, untellHow, Content, _)
   <- .remove_plan(Content, Sender).

@kqmlReceivedAskHow
+!kqml_received(Sender, askHow, Content, MsgId)
   <- .relevant_plans(Content, ListOfPlans);
      .remove_source_annot(ListOfPlans, ListOfPlansAn);
      .send(Sender, tellHow, ListOfPlansAn, MsgId).

@kqmlReceivedSignal
+!kqml_received(Sender, signal, NS::Content, _)
   :  not .list(Content) & .add_nested_source(Content, Sender, CA)
   <- .signal({+NS::CA}, type_signal).

@kqmlError
-!kqml_received(_Sender, _Per, _Content, _MsgId)[error(EID), error_msg(EMsg)]
   <- .print("Communication error -- ", EID, ": ", EMsg).
