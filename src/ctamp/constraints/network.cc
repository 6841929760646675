#include "ctamp/constraints/network.h"

#include "ctamp/common/error.h"

namespace ctamp {

int ConstraintNetwork::FindVariable(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(variables.size()); ++i) {
    if (variables[i].name == name) return i;
  }
  return -1;
}

Domain InitialDomain(const ConstraintNetwork& network) {
  Domain domain;
  domain.lo.reserve(network.variables.size());
  domain.hi.reserve(network.variables.size());
  for (const Variable& v : network.variables) {
    domain.lo.push_back(v.lo);
    domain.hi.push_back(v.hi);
  }
  return domain;
}

DomainList InitialDomains(const ConstraintNetwork& network) {
  const Domain initial = InitialDomain(network);
  DomainList list{initial};
  // Each periodic k multiplies the list by three (§VI-D): copies with k = -1, 0, +1, the
  // first periodic variable varying slowest.
  for (int var : network.periodic) {
    CTAMP_DEMAND(var >= 0 && var < static_cast<int>(network.variables.size()));
    DomainList next;
    next.reserve(list.size() * 3);
    for (const Domain& d : list) {
      for (double k : {-1.0, 0.0, 1.0}) {
        Domain copy = d;
        copy.lo[var] = k;
        copy.hi[var] = k;
        next.push_back(std::move(copy));
      }
    }
    list = std::move(next);
  }
  return list;
}

}  // namespace ctamp
