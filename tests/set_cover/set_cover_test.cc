// SPDX-License-Identifier: MIT
// formwork::GreedySetCover and GatherSetCover on hand-made instances with known answers, and
// the messages for invalid input.
#include "formwork/set_cover.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "formwork/error.h"

namespace formwork {
namespace {

SetCoverSet Set(std::vector<int> elements, double set_cost, double element_cost = 0.0) {
  return SetCoverSet{std::move(elements), set_cost, element_cost};
}

std::vector<int> ChosenSets(const SetCoverSolution& solution) {
  std::vector<int> sets;
  for (const SetCoverChoice& choice : solution.chosen) sets.push_back(choice.set);
  return sets;
}

// The exact one-line message of the formwork::Error `statement` throws.
template <typename F>
std::string ErrorMessage(F&& statement) {
  try {
    statement();
  } catch (const Error& error) {
    return error.what();
  }
  return "(no formwork::Error thrown)";
}

TEST(GreedySetCover, PrefersCheapSmallSetsOverOneExpensiveBigSet) {
  SetCoverProblem problem;
  problem.units = {1, 1, 1, 1};
  problem.sets = {Set({0, 1, 2, 3}, 4), Set({0, 1}, 1), Set({2, 3}, 1)};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{1, 2}));
  EXPECT_EQ(solution.assignment, (std::vector<int>{1, 1, 2, 2}));
  EXPECT_TRUE(solution.uncovered.empty());
  EXPECT_DOUBLE_EQ(solution.total_cost, 2.0);
  ASSERT_EQ(solution.chosen.size(), 2u);
  EXPECT_EQ(solution.chosen[1].elements, (std::vector<int>{2, 3}));
  EXPECT_DOUBLE_EQ(solution.chosen[1].units, 2.0);
  EXPECT_DOUBLE_EQ(solution.chosen[1].cost, 1.0);
}

TEST(GreedySetCover, PerUnitElementCostsDecide) {
  // Mold cost 4 and free panels (per-unit 1) against a free mold with panels at 0.9 per unit.
  SetCoverProblem problem;
  problem.units = {1, 1, 1, 1};
  problem.sets = {Set({0, 1, 2, 3}, 4, 0), Set({0, 1, 2, 3}, 0, 0.9)};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{1}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 3.6);
}

TEST(GreedySetCover, EfficiencyCountsUnitsNotElements) {
  // A covers 3 units for 1 (1/3 per unit), C covers 5 units for 2 (0.4): A first; then B and C
  // both have the two small elements left, B for 1 and C for 2.
  SetCoverProblem problem;
  problem.units = {3, 1, 1};
  problem.sets = {Set({0}, 1), Set({1, 2}, 1), Set({0, 1, 2}, 2)};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 2.0);
}

TEST(GreedySetCover, ElementsTakenLeaveTheOtherSets) {
  // Once set 0 took elements 0 and 1, set 1 is charged only for element 2 (eq. A.17).
  SetCoverProblem problem;
  problem.units = {1, 1, 1};
  problem.sets = {Set({0, 1}, 1, 1), Set({0, 1, 2}, 2, 1)};
  // Set 0: 1/2 + 1 = 1.5 per unit, set 1: 2/3 + 1 = 1.67: set 0 first, then set 1 with {2}.
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{0, 1}));
  EXPECT_EQ(solution.chosen[1].elements, (std::vector<int>{2}));
  EXPECT_DOUBLE_EQ(solution.chosen[1].cost, 3.0);
  EXPECT_DOUBLE_EQ(solution.total_cost, 6.0);
  EXPECT_DOUBLE_EQ(SetCoverAssignmentCost(problem, solution.assignment), 6.0);
}

TEST(GreedySetCover, ReportsUncoveredElementsAndStops) {
  SetCoverProblem problem;
  problem.units = {1, 1, 1, 1, 1};
  problem.sets = {Set({0, 1}, 1), Set({3}, 1), Set({}, 0)};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(solution.uncovered, (std::vector<int>{2, 4}));
  EXPECT_EQ(solution.assignment, (std::vector<int>{0, 0, -1, 1, -1}));
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 2.0);
}

TEST(GreedySetCover, EmptyProblems) {
  EXPECT_TRUE(GreedySetCover(SetCoverProblem{}).chosen.empty());
  SetCoverProblem problem;
  problem.units = {1, 2};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(solution.uncovered, (std::vector<int>{0, 1}));
  EXPECT_EQ(solution.total_cost, 0.0);
}

TEST(GreedySetCover, ZeroCostSetsComeFirstLargestFirst) {
  SetCoverProblem problem;
  problem.units = {1, 1, 1, 1};
  problem.sets = {Set({0, 1, 2, 3}, 1), Set({0}, 0), Set({1, 2}, 0)};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{2, 1, 0}));
  EXPECT_EQ(solution.chosen[2].elements, (std::vector<int>{3}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 1.0);
}

TEST(GreedySetCover, ZeroSetCostMeansPerUnitCostIsTheElementCost) {
  // c_set = 0: 1/phi = c_element whatever is left, 0.5 here, which beats set 0 (1/2 + 0.1).
  SetCoverProblem problem;
  problem.units = {1, 1};
  problem.sets = {Set({0, 1}, 1, 0.1), Set({0}, 0, 0.5)};
  const SetCoverSolution solution = GreedySetCover(problem);
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 0.5 + 1.1);
}

TEST(GreedySetCover, TiesGoToMoreUnitsThenLowerIndex) {
  SetCoverProblem problem;
  problem.units = {1, 1, 1};
  // Sets 0 and 1 have per-unit cost 1; set 1 covers more units.
  problem.sets = {Set({0}, 1), Set({1, 2}, 2)};
  EXPECT_EQ(ChosenSets(GreedySetCover(problem)), (std::vector<int>{1, 0}));
  // Identical sets: the lower index.
  problem.sets = {Set({0, 1, 2}, 2), Set({0, 1, 2}, 2)};
  EXPECT_EQ(ChosenSets(GreedySetCover(problem)), (std::vector<int>{0}));
  problem.sets = {Set({2, 1, 0}, 2, 1), Set({0, 1, 2}, 2, 1), Set({0, 1, 2}, 2, 1)};
  EXPECT_EQ(ChosenSets(GreedySetCover(problem)), (std::vector<int>{0}));
}

TEST(GreedySetCover, ZeroUnitElementsAreCoveredByTheCheapestSet) {
  SetCoverProblem problem;
  problem.units = {0, 0, 2};
  problem.sets = {Set({0, 1}, 2), Set({0, 1}, 1), Set({0}, 1), Set({2}, 1)};
  const SetCoverSolution solution = GreedySetCover(problem);
  // Set 3 has finite per-unit cost; then only zero units are left: the lower cost wins, then
  // the set covering more elements.
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{3, 1}));
  EXPECT_EQ(solution.assignment, (std::vector<int>{1, 1, 3}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 2.0);
}

TEST(GreedySetCover, RejectsBadInput) {
  SetCoverProblem problem;
  problem.units = std::vector<double>(12, 1.0);
  problem.sets = {Set({0}, 1), Set({1}, 1), Set({2}, 1), Set({3, 17}, 1)};
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }),
            "sets[3]: element 17 is out of range (12 elements)");
  problem.sets[3] = Set({-1}, 1);
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }),
            "sets[3]: element -1 is out of range (12 elements)");
  problem.sets[3] = Set({4, 5, 4}, 1);
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }), "sets[3]: element 4 appears twice");
  problem.sets[3] = Set({4}, -1);
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }), "sets[3]: set_cost is negative (-1)");
  problem.sets[3] = Set({4}, 1, std::numeric_limits<double>::infinity());
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }),
            "sets[3]: element_cost is not finite (inf)");
  problem.sets[3] = Set({4}, std::nan(""), 0);
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }), "sets[3]: set_cost is not finite (nan)");
  problem.sets[3] = Set({4}, 1, 0);
  problem.units[5] = -0.5;
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }), "units[5]: is negative (-0.5)");
  problem.units[5] = std::nan("");
  EXPECT_EQ(ErrorMessage([&] { GreedySetCover(problem); }), "units[5]: is not finite (nan)");
}

TEST(GatherSetCover, AssignsEachElementToTheCheapestDepotSet) {
  SetCoverProblem problem;
  problem.units = {1, 1, 2, 1};
  problem.sets = {Set({0, 1, 2, 3}, 5, 2), Set({2, 3}, 1, 1), Set({0, 2}, 1, 3)};
  const SetCoverSolution solution = GatherSetCover(problem, {0, 1, 2});
  EXPECT_EQ(solution.assignment, (std::vector<int>{0, 0, 1, 1}));
  // Set 2 lost everything and is dropped; depot order is kept.
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(solution.total_cost, (5 + 2 * 2) + (1 + 1 * 3));
  EXPECT_DOUBLE_EQ(SetCoverAssignmentCost(problem, solution.assignment), solution.total_cost);
}

TEST(GatherSetCover, BreaksTiesWithTheCallersKeyThenLowerIndex) {
  SetCoverProblem problem;
  problem.units = {1, 1};
  problem.sets = {Set({0, 1}, 1, 1), Set({0, 1}, 3, 1)};
  EXPECT_EQ(GatherSetCover(problem, {1, 0}).assignment, (std::vector<int>{0, 0}));
  // Maximal distances: set 1 is closer to element 1 only.
  const SetCoverTieKey distance = [](int element, int set) {
    return element == 1 && set == 1 ? 0.001 : 0.002;
  };
  const SetCoverSolution solution = GatherSetCover(problem, {1, 0}, distance);
  EXPECT_EQ(solution.assignment, (std::vector<int>{0, 1}));
  EXPECT_EQ(ChosenSets(solution), (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(solution.total_cost, 2 + 4);
}

TEST(GatherSetCover, ElementsOutsideTheDepotAreUncovered) {
  SetCoverProblem problem;
  problem.units = {1, 1, 1};
  problem.sets = {Set({0}, 1), Set({1}, 1)};
  const SetCoverSolution solution = GatherSetCover(problem, {1});
  EXPECT_EQ(solution.uncovered, (std::vector<int>{0, 2}));
  EXPECT_EQ(solution.assignment, (std::vector<int>{-1, 1, -1}));
  EXPECT_TRUE(GatherSetCover(problem, {}).chosen.empty());
}

TEST(GatherSetCover, RejectsBadDepots) {
  SetCoverProblem problem;
  problem.units = {1};
  problem.sets = std::vector<SetCoverSet>(30, Set({0}, 1));
  EXPECT_EQ(ErrorMessage([&] { GatherSetCover(problem, {0, 1, 40}); }),
            "depot[2]: set 40 is out of range (30 sets)");
  EXPECT_EQ(ErrorMessage([&] { GatherSetCover(problem, {0, 1, 2, 1}); }),
            "depot[3]: set 1 appears twice");
}

TEST(SetCoverAssignmentCost, PaysEachUsedSetOnce) {
  SetCoverProblem problem;
  problem.units = {1, 2, 3};
  problem.sets = {Set({0, 1}, 1, 0.5), Set({1, 2}, 2, 1)};
  EXPECT_DOUBLE_EQ(SetCoverAssignmentCost(problem, {0, 0, 1}), (1 + 1.5) + (2 + 3));
  EXPECT_DOUBLE_EQ(SetCoverAssignmentCost(problem, {-1, -1, -1}), 0.0);
  EXPECT_EQ(ErrorMessage([&] { SetCoverAssignmentCost(problem, {1, 0, 1}); }),
            "assignment[0]: set 1 does not contain element 0");
  EXPECT_EQ(ErrorMessage([&] { SetCoverAssignmentCost(problem, {0, 0}); }),
            "assignment: has 2 entries, expected 3");
}

}  // namespace
}  // namespace formwork
