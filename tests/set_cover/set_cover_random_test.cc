// SPDX-License-Identifier: MIT
// formwork::GreedySetCover on random instances: the approximation bound of eq. A.19 against a
// brute-force optimum, agreement with classical greedy weighted set cover when element costs
// are zero, the gather step never costing more, and a large instance for its running time.
#include "formwork/set_cover.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace formwork {
namespace {

// A random instance in which every element lies in at least one set.
SetCoverProblem RandomProblem(std::mt19937& rng, int n, int m, bool element_costs) {
  std::uniform_real_distribution<double> unit(0.2, 3.0);
  std::uniform_real_distribution<double> set_cost(0.0, 5.0);
  std::uniform_real_distribution<double> element_cost(0.0, 2.0);
  std::uniform_int_distribution<int> percent(0, 99);
  SetCoverProblem problem;
  for (int e = 0; e < n; ++e) problem.units.push_back(percent(rng) < 30 ? 1.0 : unit(rng));
  const int density = 15 + percent(rng) % 40;
  for (int k = 0; k < m; ++k) {
    SetCoverSet set;
    for (int e = 0; e < n; ++e) {
      if (percent(rng) < density) set.elements.push_back(e);
    }
    set.set_cost = percent(rng) < 10 ? 0.0 : set_cost(rng);
    set.element_cost = !element_costs || percent(rng) < 10 ? 0.0 : element_cost(rng);
    problem.sets.push_back(std::move(set));
  }
  for (int e = 0; e < n; ++e) {
    bool covered = false;
    for (const SetCoverSet& set : problem.sets) {
      covered = covered || std::count(set.elements.begin(), set.elements.end(), e) > 0;
    }
    if (!covered) problem.sets[rng() % m].elements.push_back(e);
  }
  return problem;
}

// The optimum of A.2.1 by enumerating subsets of sets; given the chosen sets, each element
// goes to the chosen set containing it with the lowest element cost.
double BruteForceOptimum(const SetCoverProblem& problem) {
  const int n = static_cast<int>(problem.units.size());
  const int m = static_cast<int>(problem.sets.size());
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 1; mask < (1u << m); ++mask) {
    std::vector<double> cheapest(n, std::numeric_limits<double>::infinity());
    double cost = 0.0;
    for (int k = 0; k < m; ++k) {
      if (!(mask & (1u << k))) continue;
      cost += problem.sets[k].set_cost;
      for (int e : problem.sets[k].elements) {
        cheapest[e] = std::min(cheapest[e], problem.sets[k].element_cost * problem.units[e]);
      }
    }
    for (int e = 0; e < n; ++e) cost += cheapest[e];
    best = std::min(best, cost);
  }
  return best;
}

// Checks a solution's internal consistency: every element assigned to a chosen set that
// contains it, per-set data and the total matching eq. A.17.
void ExpectConsistent(const SetCoverProblem& problem, const SetCoverSolution& solution) {
  double total = 0.0;
  std::vector<int> owner(problem.units.size(), -1);
  for (const SetCoverChoice& choice : solution.chosen) {
    ASSERT_FALSE(choice.elements.empty());
    for (int e : choice.elements) {
      EXPECT_EQ(owner[e], -1) << "element " << e << " assigned twice";
      owner[e] = choice.set;
    }
    total += choice.cost;
  }
  EXPECT_EQ(owner, solution.assignment);
  EXPECT_NEAR(total, solution.total_cost, 1e-9 * (1 + total));
  EXPECT_NEAR(SetCoverAssignmentCost(problem, solution.assignment), solution.total_cost,
              1e-9 * (1 + total));
}

TEST(GreedySetCover, WithinTheBoundOfA19OnRandomInstances) {
  std::mt19937 rng(20100723);
  double worst_ratio = 1.0;
  double worst_bound = 0.0;
  double worst_slack = std::numeric_limits<double>::infinity();  // smallest bound / ratio
  int optimal = 0;
  const int kInstances = 600;
  for (int trial = 0; trial < kInstances; ++trial) {
    const int n = 6 + trial % 5;
    const int m = 5 + (trial / 5) % 8;
    const SetCoverProblem problem = RandomProblem(rng, n, m, /*element_costs=*/trial % 4 != 0);
    const SetCoverSolution greedy = GreedySetCover(problem);
    ASSERT_TRUE(greedy.uncovered.empty());
    ExpectConsistent(problem, greedy);
    const double opt = BruteForceOptimum(problem);
    double total = 0.0, smallest = std::numeric_limits<double>::infinity();
    for (double a : problem.units) {
      total += a;
      smallest = std::min(smallest, a);
    }
    const double bound = 1.0 + std::log(total / smallest);
    ASSERT_LE(opt, greedy.total_cost + 1e-9) << "trial " << trial;
    if (opt == 0.0) {
      EXPECT_EQ(greedy.total_cost, 0.0) << "trial " << trial;
      continue;
    }
    const double ratio = greedy.total_cost / opt;
    EXPECT_LE(ratio, bound + 1e-9) << "trial " << trial;
    if (ratio <= 1.0 + 1e-12) ++optimal;
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst_bound = bound;
    }
    worst_slack = std::min(worst_slack, bound / ratio);
  }
  std::printf("[ set cover ] %d instances: greedy optimal in %d, worst ALG/OPT %.4f (bound "
              "there %.4f), smallest bound/ratio %.4f\n",
              kInstances, optimal, worst_ratio, worst_bound, worst_slack);
}

// Classical greedy weighted set cover written plainly: each round recomputes every set's
// uncovered units by summation and takes the best by the rule GreedySetCover documents (lower
// c_set / U, then more units, then lower cost, then more elements, then lower index).
std::vector<int> ClassicalGreedy(const SetCoverProblem& problem) {
  const int m = static_cast<int>(problem.sets.size());
  std::vector<char> covered(problem.units.size(), 0), chosen(m, 0);
  std::vector<int> order;
  for (;;) {
    int best = -1;
    double best_ratio = 0, best_units = 0, best_cost = 0;
    int best_count = 0;
    for (int k = 0; k < m; ++k) {
      if (chosen[k]) continue;
      double units = 0;
      int count = 0;
      for (int e : problem.sets[k].elements) {
        if (!covered[e]) {
          units += problem.units[e];
          ++count;
        }
      }
      if (count == 0) continue;
      const double cost = problem.sets[k].set_cost;
      const double ratio = cost == 0 ? 0 : units == 0 ? INFINITY : cost / units;
      const bool better =
          best == -1 || ratio < best_ratio ||
          (ratio == best_ratio &&
           (units > best_units ||
            (units == best_units &&
             (cost < best_cost || (cost == best_cost && count > best_count)))));
      if (better) {
        best = k;
        best_ratio = ratio;
        best_units = units;
        best_cost = cost;
        best_count = count;
      }
    }
    if (best == -1) return order;
    chosen[best] = 1;
    order.push_back(best);
    for (int e : problem.sets[best].elements) covered[e] = 1;
  }
}

TEST(GreedySetCover, EqualsClassicalGreedyWithoutElementCosts) {
  // Units multiples of 1/4 and integer costs keep every sum exact, so ties are real ties and
  // both implementations must pick the same sets in the same order.
  std::mt19937 rng(4321);
  std::uniform_int_distribution<int> quarter(1, 8), cost(0, 10), size(0, 99);
  int sets_compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 10 + trial % 50;
    const int m = 5 + trial % 40;
    SetCoverProblem problem;
    for (int e = 0; e < n; ++e) problem.units.push_back(trial % 3 == 0 ? 1.0 : quarter(rng) / 4.0);
    for (int k = 0; k < m; ++k) {
      SetCoverSet set;
      for (int e = 0; e < n; ++e) {
        if (size(rng) < 20) set.elements.push_back(e);
      }
      std::shuffle(set.elements.begin(), set.elements.end(), rng);
      set.set_cost = cost(rng);
      problem.sets.push_back(std::move(set));
    }
    const SetCoverSolution greedy = GreedySetCover(problem);
    ExpectConsistent(problem, greedy);
    std::vector<int> order;
    for (const SetCoverChoice& choice : greedy.chosen) order.push_back(choice.set);
    ASSERT_EQ(order, ClassicalGreedy(problem)) << "trial " << trial;
    sets_compared += static_cast<int>(order.size());
  }
  std::printf("[ set cover ] classical greedy agrees on 300 instances, %d chosen sets\n",
              sets_compared);
}

TEST(GatherSetCover, NeverCostsMoreThanTheGreedyAssignment) {
  std::mt19937 rng(99);
  int improved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const SetCoverProblem problem = RandomProblem(rng, 8 + trial % 30, 5 + trial % 20, true);
    const SetCoverSolution greedy = GreedySetCover(problem);
    std::vector<int> depot;
    for (const SetCoverChoice& choice : greedy.chosen) depot.push_back(choice.set);
    const SetCoverSolution gathered = GatherSetCover(problem, depot);
    ExpectConsistent(problem, gathered);
    EXPECT_TRUE(gathered.uncovered.empty());
    EXPECT_LE(gathered.total_cost, greedy.total_cost + 1e-9) << "trial " << trial;
    if (gathered.total_cost < greedy.total_cost - 1e-9) ++improved;
  }
  std::printf("[ set cover ] gather lowered the greedy cost on %d of 300 instances\n", improved);
}

TEST(GreedySetCover, LargeInstance) {
  // 2000 elements (panel areas), 10000 candidate sets of up to 40 elements each.
  std::mt19937 rng(7);
  const int n = 2000, m = 10000;
  std::uniform_real_distribution<double> area(0.5, 2.0), set_cost(1.0, 10.0), unit_cost(0, 1);
  std::uniform_int_distribution<int> size(1, 40), element(0, n - 1), offset(-30, 30);
  SetCoverProblem problem;
  for (int e = 0; e < n; ++e) problem.units.push_back(area(rng));
  long total_size = 0;
  for (int k = 0; k < m; ++k) {
    // Sets of nearby elements, as a mold fits segments of similar shape.
    SetCoverSet set;
    const int centre = element(rng);
    const int want = size(rng);
    for (int i = 0; i < want; ++i) {
      const int e = std::clamp(centre + offset(rng), 0, n - 1);
      if (std::find(set.elements.begin(), set.elements.end(), e) == set.elements.end()) {
        set.elements.push_back(e);
      }
    }
    set.set_cost = set_cost(rng);
    set.element_cost = unit_cost(rng);
    total_size += static_cast<long>(set.elements.size());
    problem.sets.push_back(std::move(set));
  }
  const auto start = std::chrono::steady_clock::now();
  const SetCoverSolution greedy = GreedySetCover(problem);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ExpectConsistent(problem, greedy);
  int assigned = 0;
  for (int s : greedy.assignment) assigned += s != -1;
  EXPECT_EQ(assigned + static_cast<int>(greedy.uncovered.size()), n);
  std::vector<int> depot;
  for (const SetCoverChoice& choice : greedy.chosen) depot.push_back(choice.set);
  const SetCoverSolution gathered = GatherSetCover(problem, depot);
  EXPECT_LE(gathered.total_cost, greedy.total_cost + 1e-9);
  std::printf("[ set cover ] %d elements, %d sets, %ld memberships: %.1f ms, %zu sets chosen, "
              "%zu uncovered, cost %.2f (gather %.2f)\n",
              n, m, total_size, 1e3 * seconds, greedy.chosen.size(), greedy.uncovered.size(),
              greedy.total_cost, gathered.total_cost);
}

}  // namespace
}  // namespace formwork
