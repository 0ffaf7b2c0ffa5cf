// a variable literal in a namespace (m::X): every belief of m, predicate by predicate in the order of Jason's ConcurrentHashMap of them (by hash, resized past 12: not the order added), a strongly negated one apart (no rule here: Jason answers one through m::X or not depending on its count of renamed variables)
m::zeta(1). m::alpha(2). m::beta. m::gamma(3,4). m::alpha(5). m::delta(x). m::eps. m::omega(0).
m::~beta. m::kappa("k"). m::lambda([1]). m::mu(1,2,3). m::nu. m::xi(a). m::pi(3).
n::other(1).
!go.
+!go <- .findall(X, m::X, L); report(L);
  +m::sigma(9); +m::tau; +m::upsilon(u); .findall(Y, m::Y, L2); report(L2);
  .findall(Z, n::Z, L3); report(L3).
