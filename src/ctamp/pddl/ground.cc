// Grounding (pddl.h's Ground): schemas to a propositional task.

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "ctamp/pddl/pddl.h"

namespace ctamp::pddl {
namespace {

// A term of a schema literal: a parameter (by index) or an object named in the domain.
struct Term {
  int param = -1;
  std::string name;
};

struct SchemaLiteral {
  std::string predicate;
  std::vector<Term> terms{};
  bool negated = false;
  bool is_static = false;  // decided at grounding time: a static predicate or '='
};

// A ground action before atoms are numbered: its atoms as text.
struct RawAction {
  int schema = 0;
  int disjunct = 0;
  std::vector<int> args;  // object indices
  std::vector<std::string> pre{}, pre_neg{}, add{}, del{};
};

std::string AtomText(const std::string& predicate, const std::vector<std::string>& args) {
  std::string out = "(" + predicate;
  for (const std::string& a : args) out += " " + a;
  return out + ")";
}

class Grounder {
 public:
  Grounder(const Domain& domain, const Problem& problem, GroundSummary* summary)
      : domain_(domain), hierarchy_(domain), summary_(summary) {
    for (const TypedName& o : domain.constants) AddObject(o);
    for (const TypedName& o : problem.objects) AddObject(o);
    std::set<std::string> changed;
    for (const ActionSchema& a : domain.actions) {
      for (const Literal& l : a.effect) changed.insert(l.atom.predicate);
    }
    for (const PredicateDecl& p : domain.predicates) {
      if (!changed.count(p.name)) static_.insert(p.name);
    }
    summary_->static_predicates = static_cast<int>(static_.size());
    for (const Atom& a : problem.init) {
      const std::string text = AtomText(a.predicate, a.args);
      if (static_.count(a.predicate)) {
        static_facts_.insert(text);
      } else {
        init_.push_back(text);
      }
    }
  }

  std::vector<RawAction> Actions() {
    std::vector<RawAction> out;
    for (std::size_t s = 0; s < domain_.actions.size(); ++s) {
      const ActionSchema& schema = domain_.actions[s];
      for (std::size_t d = 0; d < schema.precondition.size(); ++d) {
        GroundDisjunct(static_cast<int>(s), static_cast<int>(d), &out);
      }
    }
    return out;
  }

  bool IsStatic(const std::string& predicate) const {
    return predicate == "=" || static_.count(predicate) > 0;
  }

  // A static literal over objects: equality, or a static fact of the initial state.
  bool Holds(const std::string& predicate, const std::vector<std::string>& args,
             bool negated) const {
    const bool value = predicate == "=" ? args.size() == 2 && args[0] == args[1]
                                        : static_facts_.count(AtomText(predicate, args)) > 0;
    return value != negated;
  }

  const std::vector<std::string>& init() const { return init_; }
  const std::vector<std::string>& objects() const { return names_; }
  const std::unordered_map<std::string, int>& object_index() const { return index_; }

 private:
  void AddObject(const TypedName& o) {
    if (index_.count(o.name)) return;  // a problem object repeating a constant
    index_[o.name] = static_cast<int>(names_.size());
    names_.push_back(o.name);
    types_.push_back(o.type);
  }

  std::vector<int> ObjectsOfType(const std::string& type) const {
    std::vector<int> out;
    for (std::size_t o = 0; o < names_.size(); ++o) {
      if (hierarchy_.IsA(types_[o], type)) out.push_back(static_cast<int>(o));
    }
    return out;
  }

  SchemaLiteral Compile(const Literal& l, const std::vector<TypedName>& params) const {
    SchemaLiteral out{.predicate = l.atom.predicate,
                      .negated = l.negated,
                      .is_static = IsStatic(l.atom.predicate)};
    for (const std::string& a : l.atom.args) {
      Term t{.name = a};
      for (std::size_t p = 0; p < params.size(); ++p) {
        if (params[p].name == a) t.param = static_cast<int>(p);
      }
      out.terms.push_back(std::move(t));
    }
    return out;
  }

  std::vector<std::string> Args(const SchemaLiteral& l, const std::vector<int>& binding) const {
    std::vector<std::string> args;
    for (const Term& t : l.terms) args.push_back(t.param < 0 ? t.name : names_[binding[t.param]]);
    return args;
  }

  // One precondition disjunct of one schema: a depth-first walk over its parameters in an
  // order that binds the parameters of static literals early; each static literal is checked
  // at the first depth where all its parameters are bound.
  void GroundDisjunct(int s, int d, std::vector<RawAction>* out) {
    const ActionSchema& schema = domain_.actions[s];
    const int k = static_cast<int>(schema.params.size());
    std::vector<SchemaLiteral> statics, fluents, effects;
    for (const Literal& l : schema.precondition[d]) {
      SchemaLiteral c = Compile(l, schema.params);
      (c.is_static ? statics : fluents).push_back(std::move(c));
    }
    for (const Literal& l : schema.effect) effects.push_back(Compile(l, schema.params));

    std::vector<std::vector<int>> candidates(k);
    for (int p = 0; p < k; ++p) candidates[p] = ObjectsOfType(schema.params[p].type);

    // The parameter order: greedily the one that completes the most static literals, then the
    // one in the most static literals, then the one with the fewest candidates.
    std::vector<std::set<int>> uses(statics.size());
    for (std::size_t i = 0; i < statics.size(); ++i) {
      for (const Term& t : statics[i].terms) {
        if (t.param >= 0) uses[i].insert(t.param);
      }
    }
    std::vector<int> order;
    std::vector<bool> bound(k, false);
    std::vector<std::vector<int>> checks(k);  // static literals checked once order[depth] is bound
    std::vector<bool> scheduled(statics.size(), false);
    std::vector<int> ground_checks;
    for (std::size_t i = 0; i < statics.size(); ++i) {
      if (uses[i].empty()) {
        ground_checks.push_back(static_cast<int>(i));
        scheduled[i] = true;
      }
    }
    for (int depth = 0; depth < k; ++depth) {
      int best = -1;
      std::tuple<int, int, int> best_key;
      for (int p = 0; p < k; ++p) {
        if (bound[p]) continue;
        int completes = 0, appears = 0;
        for (std::size_t i = 0; i < statics.size(); ++i) {
          if (scheduled[i] || !uses[i].count(p)) continue;
          ++appears;
          const bool rest_bound = std::all_of(uses[i].begin(), uses[i].end(),
                                              [&](int q) { return q == p || bound[q]; });
          if (rest_bound) ++completes;
        }
        const std::tuple<int, int, int> key{completes, appears,
                                            -static_cast<int>(candidates[p].size())};
        if (best < 0 || key > best_key) {
          best = p;
          best_key = key;
        }
      }
      bound[best] = true;
      order.push_back(best);
      for (std::size_t i = 0; i < statics.size(); ++i) {
        if (scheduled[i]) continue;
        if (std::all_of(uses[i].begin(), uses[i].end(), [&](int q) { return bound[q]; })) {
          checks[depth].push_back(static_cast<int>(i));
          scheduled[i] = true;
        }
      }
    }

    std::vector<int> binding(k, -1);
    auto passes = [&](int i) {
      const SchemaLiteral& l = statics[i];
      return Holds(l.predicate, Args(l, binding), l.negated);
    };
    if (!std::all_of(ground_checks.begin(), ground_checks.end(), passes)) return;
    // Recursion depth is the parameter count, which the reader bounds by its nesting limit.
    auto walk = [&](auto&& self, int depth) -> void {
      if (depth == k) {
        Emit(s, d, binding, fluents, effects, out);
        return;
      }
      const int p = order[depth];
      for (int o : candidates[p]) {
        ++summary_->bindings_visited;
        binding[p] = o;
        if (std::all_of(checks[depth].begin(), checks[depth].end(), passes)) self(self, depth + 1);
      }
      binding[p] = -1;
    };
    walk(walk, 0);
  }

  void Emit(int s, int d, const std::vector<int>& binding,
            const std::vector<SchemaLiteral>& fluents, const std::vector<SchemaLiteral>& effects,
            std::vector<RawAction>* out) const {
    RawAction a{.schema = s, .disjunct = d, .args = binding};
    for (const SchemaLiteral& l : fluents) {
      (l.negated ? a.pre_neg : a.pre).push_back(AtomText(l.predicate, Args(l, binding)));
    }
    for (const SchemaLiteral& l : effects) {
      (l.negated ? a.del : a.add).push_back(AtomText(l.predicate, Args(l, binding)));
    }
    for (auto* v : {&a.pre, &a.pre_neg, &a.add, &a.del}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    for (const std::string& x : a.pre) {
      if (std::binary_search(a.pre_neg.begin(), a.pre_neg.end(), x)) return;  // contradictory
    }
    out->push_back(std::move(a));
  }

  const Domain& domain_;
  const TypeHierarchy hierarchy_;
  GroundSummary* summary_;
  std::vector<std::string> names_, types_;
  std::unordered_map<std::string, int> index_;
  std::set<std::string> static_;
  std::unordered_set<std::string> static_facts_;
  std::vector<std::string> init_;
};

// The atoms reachable from `init` when deletes are ignored, and which actions that leaves
// applicable (a fixpoint over the actions' positive preconditions).
std::unordered_set<std::string> Reachable(const std::vector<std::string>& init,
                                          const std::vector<RawAction>& actions,
                                          std::vector<bool>* applicable) {
  std::unordered_set<std::string> reached(init.begin(), init.end());
  applicable->assign(actions.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < actions.size(); ++i) {
      if ((*applicable)[i]) continue;
      const RawAction& a = actions[i];
      if (!std::all_of(a.pre.begin(), a.pre.end(),
                       [&](const std::string& x) { return reached.count(x) > 0; })) {
        continue;
      }
      (*applicable)[i] = true;
      changed = true;
      reached.insert(a.add.begin(), a.add.end());
    }
  }
  return reached;
}

}  // namespace

GroundTask Ground(const Domain& domain, const Problem& problem, GroundSummary* summary) {
  GroundSummary local;
  if (summary == nullptr) summary = &local;
  *summary = GroundSummary{};
  Grounder grounder(domain, problem, summary);
  std::vector<RawAction> raw = grounder.Actions();
  std::vector<bool> applicable;
  const std::unordered_set<std::string> reached = Reachable(grounder.init(), raw, &applicable);

  GroundTask task;
  task.atoms.assign(reached.begin(), reached.end());
  std::sort(task.atoms.begin(), task.atoms.end());
  std::unordered_map<std::string, int> atom_index;
  for (std::size_t i = 0; i < task.atoms.size(); ++i)
    atom_index[task.atoms[i]] = static_cast<int>(i);
  auto indices = [&](const std::vector<std::string>& texts) {
    std::vector<int> out;
    for (const std::string& t : texts) {
      auto it = atom_index.find(t);
      if (it != atom_index.end()) out.push_back(it->second);  // unreachable atoms never hold
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  task.init = indices(grounder.init());
  task.init.erase(std::unique(task.init.begin(), task.init.end()), task.init.end());

  // Ordered by schema, then arguments, then disjunct; equal ground actions kept once.
  std::vector<int> order;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (applicable[i]) {
      order.push_back(static_cast<int>(i));
    } else {
      ++summary->unreachable_actions;
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(raw[a].schema, raw[a].args, raw[a].disjunct) <
           std::tie(raw[b].schema, raw[b].args, raw[b].disjunct);
  });
  std::set<std::tuple<int, std::vector<int>, std::vector<int>, std::vector<int>, std::vector<int>,
                      std::vector<int>>>
      seen;
  for (int i : order) {
    const RawAction& r = raw[i];
    GroundAction a;
    a.name = domain.actions[r.schema].name;
    a.pre = indices(r.pre);
    a.pre_neg = indices(r.pre_neg);
    a.add = indices(r.add);
    a.del = indices(r.del);
    for (int o : r.args) a.args.push_back(grounder.objects()[o]);
    // PDDL's semantics: deletes first, then adds, so an atom both added and deleted holds.
    std::erase_if(a.del, [&](int x) { return std::binary_search(a.add.begin(), a.add.end(), x); });
    if (!seen.emplace(r.schema, r.args, a.pre, a.pre_neg, a.add, a.del).second) continue;
    task.actions.push_back(std::move(a));
  }

  for (const Conjunction& c : problem.goal) {
    GroundGoal g;
    bool possible = true;
    for (const Literal& l : c) {
      if (grounder.IsStatic(l.atom.predicate)) {
        possible = possible && grounder.Holds(l.atom.predicate, l.atom.args, l.negated);
        continue;
      }
      auto it = atom_index.find(AtomText(l.atom.predicate, l.atom.args));
      if (it == atom_index.end()) {
        possible = possible && l.negated;  // the atom never holds
        continue;
      }
      (l.negated ? g.neg : g.pos).push_back(it->second);
    }
    for (auto* v : {&g.pos, &g.neg}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    for (int x : g.pos) possible = possible && !std::binary_search(g.neg.begin(), g.neg.end(), x);
    if (!possible) continue;
    const bool repeated = std::any_of(task.goal.begin(), task.goal.end(), [&](const GroundGoal& h) {
      return h.pos == g.pos && h.neg == g.neg;
    });
    if (!repeated) task.goal.push_back(std::move(g));
  }
  return task;
}

}  // namespace ctamp::pddl
