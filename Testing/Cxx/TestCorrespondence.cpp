// Correspondence by index and by an id array: the permutation, and the exact messages for a wrong
// count, an id that is not a source index and a repeated id (the filter prints them as they are).
#include "Geometry/Correspondence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace pointmorph;

TEST(Correspondence, ByIndexNeedsEqualCounts)
{
  EXPECT_TRUE(correspondenceByIndex(320, 320).ok());
  const Status s = correspondenceByIndex(320, 300);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_EQ(s.message,
    "Input has 320 points but Target has 300: without a correspondence array, point i of the Target must "
    "correspond to point i of the Input. Give both the same sampling, or set CorrespondenceArrayName to a "
    "Target point array holding the Input index of each Target point.");
}

TEST(Correspondence, PermutationIsInverted)
{
  // ids[j] is the source index of target point j; order[i] is the target point of source point i.
  std::vector<std::size_t> order;
  ASSERT_TRUE(correspondenceByIds("SourceId", { 2, 0, 1 }, 3, order).ok());
  EXPECT_EQ(order, (std::vector<std::size_t>{ 1, 2, 0 }));

  std::vector<std::size_t> perm(1000);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  const std::vector<double> ids(perm.begin(), perm.end());
  ASSERT_TRUE(correspondenceByIds("SourceId", ids, perm.size(), order).ok());
  for (std::size_t j = 0; j < perm.size(); ++j)
  {
    ASSERT_EQ(order[perm[j]], j) << "target point " << j;
  }
  // The empty case is a (trivial) permutation.
  EXPECT_TRUE(correspondenceByIds("SourceId", {}, 0, order).ok());
  EXPECT_TRUE(order.empty());
}

TEST(Correspondence, WrongCount)
{
  std::vector<std::size_t> order{ 9 };
  const Status s = correspondenceByIds("SourceId", { 0, 1, 2 }, 4, order);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_EQ(s.message,
    "Input has 4 points but Target has 3: with a correspondence array every Input point needs exactly one "
    "Target point. Resample so the counts agree.");
  EXPECT_TRUE(order.empty());
}

TEST(Correspondence, IdNotASourceIndex)
{
  std::vector<double> ids(320);
  for (std::size_t j = 0; j < ids.size(); ++j)
  {
    ids[j] = double(319 - j);
  }
  ids[7] = 320;
  std::vector<std::size_t> order;
  Status s = correspondenceByIds("SourceId", ids, 320, order);
  EXPECT_EQ(s.message,
    "Correspondence array 'SourceId': Target point 7 has id 320, which is not an Input point index in "
    "[0, 319]. Ids must be a permutation of 0 .. n-1.");
  EXPECT_TRUE(order.empty());
  // Negative, fractional and non-finite ids are named the same way.
  for (double bad :
    { -1.0, 2.5, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    s = correspondenceByIds("ids", { 0, bad, 2 }, 3, order);
    EXPECT_EQ(s.code, Status::Code::InvalidInput) << bad;
    EXPECT_NE(s.message.find("Target point 1 has id"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find("[0, 2]"), std::string::npos) << s.message;
  }
}

TEST(Correspondence, RepeatedId)
{
  std::vector<std::size_t> order;
  const Status s = correspondenceByIds("SourceId", { 0, 1, 3, 1 }, 4, order);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_EQ(s.message,
    "Correspondence array 'SourceId': id 1 is repeated (Target points 1 and 3); each Input point must "
    "correspond to exactly one Target point.");
  EXPECT_TRUE(order.empty());
}

TEST(Correspondence, GlobalIdsNameSourcePointsInAnyPieceOrder)
{
  // A source read from two pieces: its points come in piece order, each with its global id. The
  // target's ids name global ids, so they must pair the same points whatever the merged order is.
  const std::size_t n = 1000;
  std::vector<std::size_t> merged(n); // merged[i]: the original (global) id of merged source point i
  std::iota(merged.begin(), merged.end(), 0);
  std::shuffle(merged.begin(), merged.end(), std::mt19937(11));
  std::vector<double> globalIds(merged.begin(), merged.end());
  for (double& g : globalIds)
  {
    g += 5000; // global ids need not start at 0
  }
  std::vector<std::size_t> targetOrder(n); // target point j corresponds to global id targetOrder[j]
  std::iota(targetOrder.begin(), targetOrder.end(), 0);
  std::shuffle(targetOrder.begin(), targetOrder.end(), std::mt19937(12));
  std::vector<double> ids(n);
  for (std::size_t j = 0; j < n; ++j)
  {
    ids[j] = static_cast<double>(targetOrder[j] + 5000);
  }
  std::vector<std::size_t> order;
  ASSERT_TRUE(correspondenceByIds("SourceId", ids, n, order, globalIds).ok());
  ASSERT_EQ(order.size(), n);
  for (std::size_t i = 0; i < n; ++i)
  {
    EXPECT_EQ(ids[order[i]], globalIds[i]) << "source point " << i;
  }
}

TEST(Correspondence, GlobalIdsErrors)
{
  std::vector<std::size_t> order;
  // A target id that is an index (2) but no global id of the source (10, 11, 12).
  Status s = correspondenceByIds("GlobalIds", { 10, 2, 12 }, 3, order, { 10, 11, 12 });
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_EQ(s.message,
    "Correspondence array 'GlobalIds': Target point 1 has id 2, which is not a global id of the Input. "
    "The Input carries GlobalIds, so the ids name Input points by their global id, not by their index.");
  EXPECT_TRUE(order.empty());
  // Two source points with one global id: a piece boundary duplicated.
  s = correspondenceByIds("GlobalIds", { 10, 11, 12 }, 3, order, { 10, 12, 12 });
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_NE(s.message.find("repeat id 12 (points 1 and 2)"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("Clean"), std::string::npos) << s.message;
  s = correspondenceByIds(
    "GlobalIds", { 10, 11, 12 }, 3, order, { 10, std::numeric_limits<double>::quiet_NaN(), 12 });
  EXPECT_NE(s.message.find("not an integer"), std::string::npos) << s.message;
  // A repeated target id is named by its global id.
  s = correspondenceByIds("GlobalIds", { 11, 10, 11 }, 3, order, { 10, 11, 12 });
  EXPECT_EQ(s.message,
    "Correspondence array 'GlobalIds': id 11 is repeated (Target points 0 and 2); each Input point must "
    "correspond to exactly one Target point.");
}
