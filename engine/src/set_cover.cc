// SPDX-License-Identifier: MIT
// Element-weighted greedy set cover (thesis A.2.2) with a lazy heap, and the gather step.
#include "formwork/set_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <string>

#include "formwork/error.h"

namespace formwork {

namespace {

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void CheckCost(double value, const std::string& where, const char* name) {
  if (!std::isfinite(value)) {
    throw Error(where, std::string(name) + " is not finite (" + Number(value) + ")");
  }
  if (value < 0.0) throw Error(where, std::string(name) + " is negative (" + Number(value) + ")");
}

std::string SetName(int k) { return "sets[" + std::to_string(k) + "]"; }

// 1/phi (eq. A.25), extended to U = 0 by its limit: c_element if c_set = 0, else infinity.
double PerUnitCost(const SetCoverSet& set, double units) {
  if (set.set_cost == 0.0) return set.element_cost;
  if (units <= 0.0) return std::numeric_limits<double>::infinity();
  return set.set_cost / units + set.element_cost;
}

// The greedy's ranking of a set with its current unassigned units and element count. Every
// field only gets worse as elements are taken (U decreases, c_set / U then cannot decrease;
// when U stays, cost stays and the count decreases), which is what the lazy heap relies on.
struct Candidate {
  double per_unit;
  double units;
  double cost;
  int count;
  int set;
  int version;
};

// True if a ranks before b.
bool Better(const Candidate& a, const Candidate& b) {
  if (a.per_unit != b.per_unit) return a.per_unit < b.per_unit;
  if (a.units != b.units) return a.units > b.units;
  if (a.cost != b.cost) return a.cost < b.cost;
  if (a.count != b.count) return a.count > b.count;
  return a.set < b.set;
}

struct WorseFirst {
  bool operator()(const Candidate& a, const Candidate& b) const { return Better(b, a); }
};

SetCoverChoice MakeChoice(const SetCoverProblem& problem, int k, std::vector<int> elements) {
  std::sort(elements.begin(), elements.end());
  SetCoverChoice choice;
  choice.set = k;
  for (int e : elements) choice.units += problem.units[e];
  choice.cost = problem.sets[k].set_cost + problem.sets[k].element_cost * choice.units;
  choice.elements = std::move(elements);
  return choice;
}

// Fills `solution`'s uncovered elements, chosen sets (in depot order, empty ones left out) and
// total cost from its assignment, which both gather steps compute element by element.
void CollectChoices(const SetCoverProblem& problem, const std::vector<int>& depot,
                    SetCoverSolution& solution) {
  std::vector<std::vector<int>> assigned(problem.sets.size());
  for (int e = 0; e < static_cast<int>(solution.assignment.size()); ++e) {
    if (solution.assignment[e] == -1) {
      solution.uncovered.push_back(e);
    } else {
      assigned[solution.assignment[e]].push_back(e);
    }
  }
  for (int k : depot) {
    if (assigned[k].empty()) continue;
    solution.chosen.push_back(MakeChoice(problem, k, std::move(assigned[k])));
    solution.total_cost += solution.chosen.back().cost;
  }
}

}  // namespace

void ValidateSetCoverProblem(const SetCoverProblem& problem) {
  const int n = static_cast<int>(problem.units.size());
  for (int e = 0; e < n; ++e) {
    const double a = problem.units[e];
    const std::string where = "units[" + std::to_string(e) + "]";
    if (!std::isfinite(a)) throw Error(where, "is not finite (" + Number(a) + ")");
    if (a < 0.0) throw Error(where, "is negative (" + Number(a) + ")");
  }
  // Duplicate check without sorting: the last set that listed each element.
  std::vector<int> seen_in(n, -1);
  for (int k = 0; k < static_cast<int>(problem.sets.size()); ++k) {
    const SetCoverSet& set = problem.sets[k];
    CheckCost(set.set_cost, SetName(k), "set_cost");
    CheckCost(set.element_cost, SetName(k), "element_cost");
    if (set.capacity < 0) {
      throw Error(SetName(k), "capacity is negative (" + std::to_string(set.capacity) + ")");
    }
    for (int e : set.elements) {
      if (e < 0 || e >= n) {
        throw Error(SetName(k), "element " + std::to_string(e) + " is out of range (" +
                                    std::to_string(n) + " elements)");
      }
      if (seen_in[e] == k) {
        throw Error(SetName(k), "element " + std::to_string(e) + " appears twice");
      }
      seen_in[e] = k;
    }
  }
}

SetCoverSolution GreedySetCover(const SetCoverProblem& problem) {
  ValidateSetCoverProblem(problem);
  const int n = static_cast<int>(problem.units.size());
  const int m = static_cast<int>(problem.sets.size());

  // Element -> sets containing it, compressed rows.
  std::vector<int> row_start(n + 1, 0);
  for (const SetCoverSet& set : problem.sets) {
    for (int e : set.elements) ++row_start[e + 1];
  }
  for (int e = 0; e < n; ++e) row_start[e + 1] += row_start[e];
  std::vector<int> containing(row_start[n]);
  {
    std::vector<int> fill(row_start.begin(), row_start.end() - 1);
    for (int k = 0; k < m; ++k) {
      for (int e : problem.sets[k].elements) containing[fill[e]++] = k;
    }
  }

  std::vector<double> units(m, 0.0);
  std::vector<int> count(m, 0);
  std::vector<int> version(m, 0);
  for (int k = 0; k < m; ++k) {
    for (int e : problem.sets[k].elements) units[k] += problem.units[e];
    count[k] = static_cast<int>(problem.sets[k].elements.size());
  }
  std::vector<int> assignment(n, -1);
  // The unassigned elements a set with a capacity would take: the `capacity` largest units.
  auto capped = [&](int k) {
    std::vector<int> open;
    for (int e : problem.sets[k].elements) {
      if (assignment[e] == -1) open.push_back(e);
    }
    const size_t keep = std::min(open.size(), static_cast<size_t>(problem.sets[k].capacity));
    std::partial_sort(open.begin(), open.begin() + static_cast<std::ptrdiff_t>(keep), open.end(), [&](int a, int b) {
      return problem.units[a] != problem.units[b] ? problem.units[a] > problem.units[b] : a < b;
    });
    open.resize(keep);
    return open;
  };
  auto current = [&](int k) {
    const SetCoverSet& set = problem.sets[k];
    double u = units[k];
    int c = count[k];
    if (set.capacity > 0 && c > set.capacity) {
      // Only what the set may take counts; this too only gets worse as elements are taken.
      u = 0;
      for (int e : capped(k)) u += problem.units[e];
      c = set.capacity;
    }
    return Candidate{PerUnitCost(set, u), u, set.set_cost + set.element_cost * u, c, k, version[k]};
  };

  std::priority_queue<Candidate, std::vector<Candidate>, WorseFirst> heap;
  for (int k = 0; k < m; ++k) {
    if (count[k] > 0) heap.push(current(k));
  }

  SetCoverSolution solution;
  while (!heap.empty()) {
    const Candidate top = heap.top();
    heap.pop();
    const int k = top.set;
    if (count[k] == 0) continue;  // everything it had was taken (or it was chosen)
    if (top.version != version[k]) {
      heap.push(current(k));  // stale: its true rank is no better, so re-rank it
      continue;
    }
    std::vector<int> taken;
    taken.reserve(count[k]);
    const bool limited = problem.sets[k].capacity > 0 && count[k] > problem.sets[k].capacity;
    for (int e : limited ? capped(k) : problem.sets[k].elements) {
      if (assignment[e] != -1) continue;
      assignment[e] = k;
      taken.push_back(e);
      for (int i = row_start[e]; i < row_start[e + 1]; ++i) {
        const int other = containing[i];
        if (other == k) continue;
        // Clamped so rounding never makes U negative; subtraction of A_s >= 0 keeps U
        // non-increasing, so the heap order stays valid.
        units[other] = std::max(0.0, units[other] - problem.units[e]);
        --count[other];
        ++version[other];
      }
    }
    count[k] = 0;
    solution.chosen.push_back(MakeChoice(problem, k, std::move(taken)));
    solution.total_cost += solution.chosen.back().cost;
  }
  solution.assignment = std::move(assignment);
  for (int e = 0; e < n; ++e) {
    if (solution.assignment[e] == -1) solution.uncovered.push_back(e);
  }
  return solution;
}

SetCoverSolution GatherSetCover(const SetCoverProblem& problem, const std::vector<int>& depot,
                                const SetCoverTieKey& tie_key) {
  ValidateSetCoverProblem(problem);
  const int n = static_cast<int>(problem.units.size());
  const int m = static_cast<int>(problem.sets.size());
  std::vector<char> in_depot(m, 0);
  for (int i = 0; i < static_cast<int>(depot.size()); ++i) {
    const int k = depot[i];
    const std::string where = "depot[" + std::to_string(i) + "]";
    if (k < 0 || k >= m) {
      throw Error(where, "set " + std::to_string(k) + " is out of range (" + std::to_string(m) +
                             " sets)");
    }
    if (in_depot[k]) throw Error(where, "set " + std::to_string(k) + " appears twice");
    in_depot[k] = 1;
  }

  SetCoverSolution solution;
  solution.assignment.assign(n, -1);
  std::vector<double> best_cost(n, 0.0);
  for (int k : depot) {
    const SetCoverSet& set = problem.sets[k];
    for (int e : set.elements) {
      const double cost = set.element_cost * problem.units[e];
      int& best = solution.assignment[e];
      bool wins = best == -1 || cost < best_cost[e];
      if (!wins && cost == best_cost[e]) {
        if (tie_key) {
          const double mine = tie_key(e, k);
          const double theirs = tie_key(e, best);
          wins = mine < theirs || (!(theirs < mine) && k < best);
        } else {
          wins = k < best;
        }
      }
      if (wins) {
        best = k;
        best_cost[e] = cost;
      }
    }
  }

  CollectChoices(problem, depot, solution);
  return solution;
}

SetCoverSolution GatherSetCoverFrom(const SetCoverProblem& problem, const SetCoverSolution& start,
                                    const SetCoverTieKey& tie_key) {
  ValidateSetCoverProblem(problem);
  const int n = static_cast<int>(problem.units.size());
  const int m = static_cast<int>(problem.sets.size());
  if (static_cast<int>(start.assignment.size()) != n) {
    throw Error("start", "has " + std::to_string(start.assignment.size()) + " assignments, expected " +
                             std::to_string(n));
  }
  std::vector<int> depot;
  std::vector<char> in_depot(m, 0);
  for (const SetCoverChoice& choice : start.chosen) {
    if (choice.set < 0 || choice.set >= m || in_depot[choice.set]) {
      throw Error("start", "chosen set " + std::to_string(choice.set) + " is out of range or repeated");
    }
    in_depot[choice.set] = 1;
    depot.push_back(choice.set);
  }
  std::vector<int> load(m, 0);
  for (int e = 0; e < n; ++e) {
    const int k = start.assignment[e];
    if (k == -1) continue;
    if (k < 0 || k >= m || !in_depot[k]) {
      throw Error("start", "assignment[" + std::to_string(e) + "] is not a chosen set");
    }
    ++load[k];
  }
  for (int k : depot) {
    if (problem.sets[k].capacity > 0 && load[k] > problem.sets[k].capacity) {
      throw Error("start", SetName(k) + " holds " + std::to_string(load[k]) + " elements, over its capacity " +
                               std::to_string(problem.sets[k].capacity));
    }
  }
  std::vector<std::vector<int>> depot_sets_of(n);  // element -> depot sets containing it, ascending
  for (int k = 0; k < m; ++k) {
    if (!in_depot[k]) continue;
    for (int e : problem.sets[k].elements) depot_sets_of[e].push_back(k);
  }
  SetCoverSolution solution;
  solution.assignment = start.assignment;
  auto cost_of = [&](int e, int k) { return problem.sets[k].element_cost * problem.units[e]; };
  for (int e = 0; e < n; ++e) {
    int& best = solution.assignment[e];
    if (best == -1) continue;
    const int from = best;
    for (int k : depot_sets_of[e]) {
      if (k == best) continue;
      if (problem.sets[k].capacity > 0 && load[k] >= problem.sets[k].capacity) continue;
      const double mine = cost_of(e, k), theirs = cost_of(e, best);
      bool wins = mine < theirs;
      if (!wins && mine == theirs) {
        if (tie_key) {
          const double a = tie_key(e, k), b = tie_key(e, best);
          wins = a < b || (!(b < a) && k < best);
        } else {
          wins = k < best;
        }
      }
      if (wins) best = k;
    }
    if (best != from) {
      --load[from];
      ++load[best];
    }
  }
  CollectChoices(problem, depot, solution);
  return solution;
}

double SetCoverAssignmentCost(const SetCoverProblem& problem, const std::vector<int>& assignment) {
  ValidateSetCoverProblem(problem);
  const int n = static_cast<int>(problem.units.size());
  const int m = static_cast<int>(problem.sets.size());
  if (static_cast<int>(assignment.size()) != n) {
    throw Error("assignment", "has " + std::to_string(assignment.size()) + " entries, expected " +
                                  std::to_string(n));
  }
  std::vector<double> units(m, 0.0);
  std::vector<char> used(m, 0);
  for (int e = 0; e < n; ++e) {
    const int k = assignment[e];
    if (k == -1) continue;
    const std::string where = "assignment[" + std::to_string(e) + "]";
    if (k < 0 || k >= m) {
      throw Error(where, "set " + std::to_string(k) + " is out of range (" + std::to_string(m) +
                             " sets)");
    }
    const std::vector<int>& members = problem.sets[k].elements;
    if (std::find(members.begin(), members.end(), e) == members.end()) {
      throw Error(where, "set " + std::to_string(k) + " does not contain element " +
                             std::to_string(e));
    }
    used[k] = 1;
    units[k] += problem.units[e];
  }
  double total = 0.0;
  for (int k = 0; k < m; ++k) {
    if (used[k]) total += problem.sets[k].set_cost + problem.sets[k].element_cost * units[k];
  }
  return total;
}

}  // namespace formwork
