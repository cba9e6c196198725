// A chain stage's answer to a re-published sample (common/stream/include/pivot/stream/answer_cache.hpp).
#include <gtest/gtest.h>

#include <string>

#include "pivot/stream/answer_cache.hpp"

using pivot::AnswerCache;

TEST(AnswerCache, NewRepeatOld) {
  AnswerCache<std::string> c;
  using K = AnswerCache<std::string>::Kind;
  EXPECT_EQ(c.classify(0), K::New);  // before any answer, even sample 0
  c.remember(0, "a0");
  EXPECT_EQ(c.classify(0), K::Repeat);
  EXPECT_EQ(c.last(), "a0");
  EXPECT_EQ(c.classify(1), K::New);
  c.remember(5, "a5");
  EXPECT_EQ(c.classify(4), K::Old);
  EXPECT_EQ(c.classify(5), K::Repeat);
  EXPECT_EQ(c.last(), "a5");
  EXPECT_EQ(c.classify(6), K::New);
}
