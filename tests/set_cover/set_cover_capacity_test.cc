// SPDX-License-Identifier: MIT
// Set capacities (a mold's panel limit, thesis 4.4): the greedy takes at most `capacity`
// elements per set, so identical copies of a set are bought when one is not enough, and the
// gather step that starts from the greedy keeps the capacities.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "formwork/error.h"
#include "formwork/set_cover.h"

namespace formwork {
namespace {

std::vector<int> Loads(const SetCoverProblem& problem, const SetCoverSolution& solution) {
  std::vector<int> loads(problem.sets.size(), 0);
  for (int k : solution.assignment) {
    if (k >= 0) ++loads[k];
  }
  return loads;
}

TEST(SetCoverCapacity, OneCheapSetIsBoughtAgainWhenItIsFull) {
  // Six unit elements; a cheap mold fits all of them, an expensive one too.
  SetCoverProblem problem;
  problem.units.assign(6, 1.0);
  const SetCoverSet cheap{{0, 1, 2, 3, 4, 5}, 10.0, 1.0};
  const SetCoverSet dear{{0, 1, 2, 3, 4, 5}, 100.0, 1.0};
  problem.sets = {cheap, dear};
  const SetCoverSolution free = GreedySetCover(problem);
  ASSERT_EQ(free.chosen.size(), 1u);
  EXPECT_EQ(free.chosen[0].set, 0);
  EXPECT_DOUBLE_EQ(free.total_cost, 16.0);

  // At most 4 panels per mold: two copies of the cheap mold (4 + 2), never the dear one.
  SetCoverProblem limited;
  limited.units = problem.units;
  for (int copy = 0; copy < 2; ++copy) {
    SetCoverSet set = cheap;
    set.capacity = 4;
    limited.sets.push_back(set);
  }
  SetCoverSet limited_dear = dear;
  limited_dear.capacity = 4;
  limited.sets.push_back(limited_dear);
  const SetCoverSolution greedy = GreedySetCover(limited);
  EXPECT_TRUE(greedy.uncovered.empty());
  ASSERT_EQ(greedy.chosen.size(), 2u);
  EXPECT_EQ(greedy.chosen[0].set, 0);
  EXPECT_EQ(greedy.chosen[0].elements, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(greedy.chosen[1].set, 1);
  EXPECT_EQ(greedy.chosen[1].elements, (std::vector<int>{4, 5}));
  EXPECT_DOUBLE_EQ(greedy.total_cost, 26.0);
  EXPECT_DOUBLE_EQ(SetCoverAssignmentCost(limited, greedy.assignment), greedy.total_cost);
}

TEST(SetCoverCapacity, TheLargestElementsGoFirstAndRankTheSet) {
  // Units 1, 5, 2, 4: a set of capacity 2 takes the 5 and the 4, so its per-unit cost is
  // 9 / 9 + 0, lower than the uncapped set's 30 / 12.
  SetCoverProblem problem;
  problem.units = {1, 5, 2, 4};
  problem.sets = {{{0, 1, 2, 3}, 30.0, 0.0}, {{0, 1, 2, 3}, 9.0, 0.0, 2}};
  const SetCoverSolution solution = GreedySetCover(problem);
  ASSERT_GE(solution.chosen.size(), 2u);
  EXPECT_EQ(solution.chosen[0].set, 1);
  EXPECT_EQ(solution.chosen[0].elements, (std::vector<int>{1, 3}));
  EXPECT_EQ(solution.chosen[1].set, 0);
  EXPECT_EQ(solution.chosen[1].elements, (std::vector<int>{0, 2}));
}

TEST(SetCoverCapacity, RandomProblemsKeepEveryCapacityThroughGreedyAndGather) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 5 + static_cast<int>(random() % 30), m = 1 + static_cast<int>(random() % 12);
    SetCoverProblem problem;
    std::uniform_real_distribution<double> unit(0.5, 3.0), cost(0.0, 20.0);
    for (int e = 0; e < n; ++e) problem.units.push_back(trial % 2 ? 1.0 : unit(random));
    for (int k = 0; k < m; ++k) {
      SetCoverSet set;
      for (int e = 0; e < n; ++e) {
        if (random() % 3 == 0) set.elements.push_back(e);
      }
      set.set_cost = cost(random);
      set.element_cost = 0.1 * cost(random);
      set.capacity = static_cast<int>(random() % 5);  // 0: no limit
      problem.sets.push_back(set);
    }
    const SetCoverSolution greedy = GreedySetCover(problem);
    const SetCoverSolution gathered = GatherSetCoverFrom(problem, greedy);
    for (const SetCoverSolution* solution : {&greedy, &gathered}) {
      const std::vector<int> loads = Loads(problem, *solution);
      for (int k = 0; k < m; ++k) {
        if (problem.sets[k].capacity > 0) EXPECT_LE(loads[k], problem.sets[k].capacity) << "trial " << trial;
      }
      EXPECT_NEAR(SetCoverAssignmentCost(problem, solution->assignment), solution->total_cost, 1e-9);
    }
    EXPECT_EQ(gathered.uncovered, greedy.uncovered) << "trial " << trial;
    EXPECT_LE(gathered.total_cost, greedy.total_cost + 1e-9) << "trial " << trial;
    // Without capacities a set is chosen for all it has: nothing is left uncovered that a set
    // contains; with them, elements may stay uncovered only when every set containing them is full.
    for (int e : greedy.uncovered) {
      for (int k = 0; k < m; ++k) {
        for (int member : problem.sets[k].elements) {
          if (member != e) continue;
          EXPECT_GT(problem.sets[k].capacity, 0) << "trial " << trial;
          EXPECT_EQ(Loads(problem, greedy)[k], problem.sets[k].capacity) << "trial " << trial;
        }
      }
    }
  }
}

TEST(SetCoverCapacity, GatherMovesToCheaperSetsOnlyWhileTheyHaveRoom) {
  // Greedy picks the set with the cheaper mold (it covers all four); the gather step moves as
  // many elements as fit (2) to the set with the cheaper panels, which the greedy also chose.
  SetCoverProblem problem;
  problem.units.assign(4, 1.0);
  problem.sets = {{{0, 1, 2, 3}, 1.0, 5.0, 4}, {{0, 1}, 0.0, 1.0, 2}};
  SetCoverSolution start;
  start.assignment = {0, 0, 0, 0};
  start.chosen = {{0, {0, 1, 2, 3}, 4.0, 21.0}, {1, {}, 0.0, 0.0}};
  // A start with an empty chosen set is allowed: it is the depot.
  const SetCoverSolution gathered = GatherSetCoverFrom(problem, start);
  EXPECT_EQ(gathered.assignment, (std::vector<int>{1, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(gathered.total_cost, 1.0 + 10.0 + 2.0);
  const std::vector<int> loads = Loads(problem, gathered);
  EXPECT_LE(loads[1], 2);
}

TEST(SetCoverCapacity, BadCapacitiesAndStartsAreRefused) {
  SetCoverProblem problem;
  problem.units.assign(2, 1.0);
  problem.sets = {{{0, 1}, 1.0, 1.0, -1}};
  try {
    GreedySetCover(problem);
    FAIL() << "negative capacity accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sets[0]: capacity is negative (-1)"), std::string::npos) << e.what();
  }
  problem.sets[0].capacity = 1;
  SetCoverSolution over;
  over.assignment = {0, 0};
  over.chosen = {{0, {0, 1}, 2.0, 3.0}};
  try {
    GatherSetCoverFrom(problem, over);
    FAIL() << "a start over capacity accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("over its capacity 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace formwork
