// goal meta events of namespaced goals: ^!ns::g plans hear ns::g's states (not g's), a module's ^!h plan hears its own goal
!ns::g.
+!ns::g <- act1.
^!ns::g[state(S)] <- report(meta(S)).
^!g[state(S)] <- report(default_meta(S)).
{ begin namespace(m) }
!h.
+!h <- act2.
^!h[state(S)] <- report(m_meta(S)).
{ end }
