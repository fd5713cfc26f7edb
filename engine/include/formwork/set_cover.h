// SPDX-License-Identifier: MIT
// Element-weighted set cover (thesis Appendix A.2, section 4.3.2 "Set Cover", "Algorithm"): the
// discrete step of paneling picks a mold depot and assigns every segment to one mold at low
// cost. Elements are segments (units = panel areas, or 1 each), sets are candidate molds with
// the segments they fit within the thresholds. Also the gather step that reassigns segments to
// the cheapest mold of a chosen depot (last paragraph of 4.3.2).
#pragma once

#include <functional>
#include <vector>

namespace formwork {

/// One candidate set S_k (a mold and the segments it can produce).
struct SetCoverSet {
  /// Element indices in [0, #elements), no duplicates, any order. May be empty (never chosen).
  std::vector<int> elements;
  /// c_set^k >= 0, finite: paid once if the set is chosen (mold cost).
  double set_cost = 0.0;
  /// c_element^k >= 0, finite: paid per unit of every element assigned to the set (panel cost
  /// per square metre, or per panel when units are 1).
  double element_cost = 0.0;
  /// Most elements the set may be assigned (a mold's panel limit); 0: no limit. A set with a
  /// capacity is ranked by the units of the `capacity` largest of its unassigned elements and,
  /// when chosen, takes those (larger units first, then lower index). Two sets with the same
  /// elements stand for two copies of a mold.
  int capacity = 0;
};

/// The problem of A.2.1: cover every element by exactly one chosen set that contains it. The
/// cost of a chosen set k with assigned elements E_k is c_set^k + c_element^k * sum_{s in E_k} A_s
/// (eq. A.17); the total cost is the sum over chosen sets.
struct SetCoverProblem {
  /// A_s per element, #elements entries, each >= 0 and finite (areas, or 1 each).
  std::vector<double> units;
  std::vector<SetCoverSet> sets;
};

/// A chosen set and what it was assigned.
struct SetCoverChoice {
  int set = -1;               ///< index into SetCoverProblem::sets
  std::vector<int> elements;  ///< elements assigned to it, ascending; never empty
  double units = 0.0;         ///< sum of A_s over `elements`
  double cost = 0.0;          ///< c_set + c_element * units (eq. A.17)
};

/// A solution: chosen sets, assignment and cost.
struct SetCoverSolution {
  /// Chosen sets; for GreedySetCover in the order the greedy picked them, for GatherSetCover in
  /// depot order (depot sets that received no element are left out).
  std::vector<SetCoverChoice> chosen;
  /// Per element, #elements entries: the index into SetCoverProblem::sets of the set it is
  /// assigned to, or -1 for an element in `uncovered`.
  std::vector<int> assignment;
  /// Elements no candidate set contains (for GatherSetCover: no depot set), ascending. They
  /// are not part of the cover or its cost; the caller handles them (paneling: a custom cubic).
  std::vector<int> uncovered;
  /// Sum of `chosen[i].cost`.
  double total_cost = 0.0;
};

/// Throws formwork::Error unless `problem` meets the contract above. The message is one line
/// naming the entry, e.g. "sets[3]: element 17 is out of range (12 elements)",
/// "sets[2]: element 4 appears twice", "sets[0]: set_cost is negative (-1)",
/// "units[5]: is not finite (nan)".
void ValidateSetCoverProblem(const SetCoverProblem& problem);

/// The greedy algorithm of A.2.2. Repeatedly chooses the set of highest efficiency
/// phi = U / (c_set + c_element U) (eq. A.18), U = sum of A_s over its still unassigned
/// elements, and assigns those elements to it permanently; stops when every element some set
/// contains is assigned. Guarantee (eq. A.19): cost <= (1 + ln(A_tot / A_min)) * optimum for
/// A_min > 0 (A_tot, A_min over the covered elements).
///
/// The comparison uses the per-unit cost 1/phi = c_set / U + c_element (eq. A.25), which is
/// what makes zero costs well defined: a set with c_set = 0 has per-unit cost c_element whatever
/// U is (so a set with both costs zero has infinite efficiency and is taken first), and a set
/// with c_set > 0 whose unassigned elements all have A_s = 0 has infinite per-unit cost (taken
/// only when nothing better is left, but still taken, so those elements get covered).
/// Ties are broken deterministically, in this order: lower per-unit cost, then more unassigned
/// units U, then lower current cost, then more unassigned elements, then lower set index.
/// Comparisons are exact on doubles; U is kept by subtracting A_s as elements are taken, so
/// mathematical ties are seen as ties when the units and costs are exactly representable sums
/// (integers, multiples of a power of two).
///
/// Cost O((#sets + total set sizes) log #sets): every criterion above only gets worse as
/// elements are taken, so a lazy max-heap re-evaluates a stale entry when it reaches the top.
/// Throws formwork::Error for invalid input (see ValidateSetCoverProblem).
SetCoverSolution GreedySetCover(const SetCoverProblem& problem);

/// Secondary key for GatherSetCover ties: called as tie_key(element, set) for sets with the
/// same element cost; the smaller value wins (paneling: maximal distance of the mold to the
/// segment's curve network). Must be deterministic; NaN never wins a comparison.
using SetCoverTieKey = std::function<double(int element, int set)>;

/// Gather step (4.3.2, last paragraph): with the depot fixed, assigns every element to the
/// depot set containing it with the lowest element cost c_element^k * A_s; among equal costs the
/// smaller `tie_key` (if given), then the lower set index. Depot sets left without elements are
/// dropped, so with `depot` = the sets GreedySetCover chose the total cost never increases.
/// `depot`: indices into problem.sets, no duplicates, any order.
/// Throws formwork::Error for an invalid problem or "depot[2]: set 40 is out of range
/// (30 sets)" / "depot[3]: set 7 appears twice".
SetCoverSolution GatherSetCover(const SetCoverProblem& problem, const std::vector<int>& depot,
                                const SetCoverTieKey& tie_key = {});

/// Gather step that keeps capacities: starting from `start` (a solution of `problem` whose
/// chosen sets are the depot, e.g. GreedySetCover's, within every set's capacity), moves each
/// element in ascending order to the depot set containing it with the lowest element cost that
/// still has room, if that is cheaper than where it is (equal costs: the smaller `tie_key`,
/// then the lower set index). Never uncovers an element, never exceeds a capacity, never raises
/// the total cost; depot sets left without elements are dropped. Throws formwork::Error for an
/// invalid problem or a `start` that does not fit it.
SetCoverSolution GatherSetCoverFrom(const SetCoverProblem& problem, const SetCoverSolution& start,
                                    const SetCoverTieKey& tie_key = {});

/// Cost (eq. A.17 summed) of an assignment: `assignment` has #elements entries, each -1 (left
/// out) or a set that contains the element; every set used is paid once. Throws formwork::Error
/// ("assignment[4]: set 2 does not contain element 4") otherwise.
double SetCoverAssignmentCost(const SetCoverProblem& problem, const std::vector<int>& assignment);

}  // namespace formwork
