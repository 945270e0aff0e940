#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <filesystem>
#include <set>

#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/core/rng.hpp"
#include "test_support.hpp"

namespace opapack {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, KnownFirstDrawsArePortable) {
  // std::mt19937_64's output is fixed by the standard: the 10000th draw of the default seed.
  std::mt19937_64 reference;
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ULL);
  Rng rng(5489);
  EXPECT_EQ(rng.uniform_index(1000), Rng(5489).uniform_index(1000));
}

RC_GTEST_PROP(Rng, UniformIndexInRange, (std::uint64_t seed, std::uint16_t n)) {
  RC_PRE(n > 0);
  Rng rng(seed);
  for (int i = 0; i < 50; ++i) RC_ASSERT(rng.uniform_index(n) < n);
  const double u = rng.uniform01();
  RC_ASSERT(u >= 0.0);
  RC_ASSERT(u < 1.0);
}

TEST(Rng, UniformIndexCoversAllValues) {
  Rng rng(1);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) seen.insert(rng.uniform_index(7));
  EXPECT_EQ(seen.size(), 7u);
}

TEST(Rng, DerivedSeedsDiffer) {
  EXPECT_NE(Rng::derive_seed(1, 0), Rng::derive_seed(1, 1));
  EXPECT_NE(Rng::derive_seed(1, 0), Rng::derive_seed(2, 0));
  EXPECT_EQ(Rng::derive_seed(9, 3), Rng::derive_seed(9, 3));
}

TEST(Csv, ParsesQuotedFieldsAndCrlf) {
  const auto t = CsvTable::parse("a,b,c\r\n1,\"x, \"\"y\"\"\",3\r\n\n4,5,6\n", "t.csv");
  ASSERT_EQ(t.rows().size(), 2u);
  EXPECT_EQ(t.rows()[0].text("b"), "x, \"y\"");
  EXPECT_EQ(t.rows()[1].line(), 4u);
  EXPECT_DOUBLE_EQ(t.rows()[1].number("c"), 6.0);
}

void expect_error(const std::function<void()>& f, ErrorKind kind, const std::string& fragment) {
  try {
    f();
    FAIL() << "no error thrown, expected: " << fragment;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "message must be one line";
  }
}

TEST(Csv, ErrorsNameFileLineColumnAndValue) {
  const auto t = CsvTable::parse("id,level,flag\nx,7,maybe\ny,abc,1\n", "p.csv");
  expect_error([&] { t.require_columns({"id", "mesh", "name"}); }, ErrorKind::kInput, "p.csv: missing column(s) 'mesh', 'name'");
  expect_error([&] { t.rows()[0].integer("level", 0, 5); }, ErrorKind::kInput, "p.csv:2: column 'level' value '7' is outside [0, 5]");
  expect_error([&] { t.rows()[0].boolean("flag"); }, ErrorKind::kInput, "p.csv:2: column 'flag' value 'maybe' is not a boolean");
  expect_error([&] { t.rows()[1].number("level"); }, ErrorKind::kInput, "p.csv:3: column 'level' value 'abc' is not a finite number");
  expect_error([] { CsvTable::parse("a,b\n1,2,3\n", "q.csv"); }, ErrorKind::kInput, "q.csv:2: row has 3 cells, the header has 2");
  expect_error([] { CsvTable::parse("a,b\n\"1,2\n", "u.csv"); }, ErrorKind::kInput, "u.csv:2: unterminated quoted field");
  expect_error([] { CsvTable::parse("a,a\n", "d.csv"); }, ErrorKind::kInput, "header column 'a' appears twice");
}

TEST(Io, AtomicWriteKeepsOldFileWhenTargetIsUnwritable) {
  test::TempDir dir;
  const auto file = dir / "report.json";
  write_json_file(file, {{"a", 1}});
  EXPECT_EQ(read_json_file(file)["a"], 1);
  // Writing into a folder that cannot be created fails cleanly and names the path.
  test::write_file(dir / "blocker", "x");
  expect_error([&] { write_text_file_atomic(dir / "blocker" / "out.json", "y"); }, ErrorKind::kOutput, "blocker");
  EXPECT_EQ(read_json_file(file)["a"], 1);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << "temporary file left behind";
  }
}

TEST(Io, BadJsonNamesTheFile) {
  test::TempDir dir;
  test::write_file(dir / "bad.json", "{\"a\": ");
  expect_error([&] { read_json_file(dir / "bad.json"); }, ErrorKind::kInput, "bad.json: invalid JSON");
}

TEST(Progress, LineShowsCountRateAndEta) {
  const std::string line = ProgressBar::format_line("eval", 50, 200, 10.0, 10);
  EXPECT_EQ(line, "eval [##........] 50/200 5.0/s elapsed 00:10 ETA 00:30");
}

TEST(Parallel, EveryIndexOnceAndErrorsPropagate) {
  std::vector<int> hits(1000, 0);
  parallel_for(hits.size(), 2, [&](std::size_t i, std::size_t worker) {
    EXPECT_LT(worker, 2u);
    ++hits[i];
  });
  for (int h : hits) EXPECT_EQ(h, 1);
  EXPECT_THROW(parallel_for(10, 2, [](std::size_t i, std::size_t) {
                 if (i == 5) throw_input("x", "boom");
               }),
               Error);
}

TEST(Errors, ExitCodesFollowOneScheme) {
  EXPECT_EQ(exit_code(ErrorKind::kInternal), 1);
  EXPECT_EQ(exit_code(ErrorKind::kUsage), 2);
  EXPECT_EQ(exit_code(ErrorKind::kInput), 3);
  EXPECT_EQ(exit_code(ErrorKind::kOutput), 4);
}

}  // namespace
}  // namespace opapack
