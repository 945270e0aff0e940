#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>
#include <thread>

#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/core/paths.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/core/text.hpp"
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
  // opapack's own distributions on top of it, pinned: any change to them changes every sequence.
  Rng rng(5489);
  EXPECT_EQ(rng.uniform_index(1000), 30u);
  EXPECT_EQ(rng.uniform_index(1000), 908u);
  EXPECT_DOUBLE_EQ(rng.uniform01(), 0.71067122897865542);
  EXPECT_EQ(rng.uniform_int(-5, 5), -2);
  EXPECT_EQ(Rng::derive_seed(7, 3), 10753165928301472203ULL);
}

TEST(Rng, NormalDrawsHaveTheirMeanAndSpreadAndRepeatBySeed) {
  Rng rng(11), same(11);
  constexpr int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(2.0, 0.5);
    ASSERT_TRUE(std::isfinite(x));
    ASSERT_EQ(x, same.normal(2.0, 0.5));
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 2.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 0.5, 0.005);
  EXPECT_EQ(Rng(3).normal(0.0, 0.0), 0.0);
}

TEST(Rng, UniformIntCoversRangesWiderThanInt64) {
  // hi - lo overflows int64 here; the draws must still be in range (and, under UBSan, defined).
  constexpr auto lo = std::numeric_limits<std::int64_t>::min(), hi = std::numeric_limits<std::int64_t>::max();
  Rng rng(5489);
  for (int skip = 0; skip < 2; ++skip) rng.uniform_index(1000);  // the draws pinned above, in the same order
  rng.uniform01();
  rng.uniform_int(-5, 5);
  EXPECT_EQ(rng.uniform_int(lo, hi), -8867883758287036212LL);
  EXPECT_EQ(rng.uniform_int(lo, 0), -1754245796534848810LL);
  Rng wide(1);
  for (int i = 0; i < 1000; ++i) {
    const auto v = wide.uniform_int(lo, 1);
    EXPECT_LE(v, 1);
    EXPECT_EQ(wide.uniform_int(3, 3), 3);
  }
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

// No temporary file may stay behind in `folder` after a write, failed or not.
void expect_no_temporary_files(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << "temporary file left behind: " << entry.path();
  }
}

TEST(Io, AFailedWriteKeepsTheOldFileWhole) {
  test::TempDir dir;
  const auto file = dir / "report.json";
  write_json_file(file, {{"a", 1}});
  // A writer that fails half-way, one that writes nothing, and a folder that cannot be created.
  expect_error(
      [&] {
        write_file_atomic(file, [&](const std::filesystem::path& temporary) {
          test::write_file(temporary, "{\"a\": 2, \"trunc");
          throw_output(file.string(), "disk full");
        });
      },
      ErrorKind::kOutput, "disk full");
  expect_error([&] { write_file_atomic(file, [](const std::filesystem::path&) {}); }, ErrorKind::kOutput, "report.json");
  test::write_file(dir / "blocker", "x");
  expect_error([&] { write_text_file_atomic(dir / "blocker" / "out.json", "y"); }, ErrorKind::kOutput, "blocker");
  EXPECT_EQ(read_json_file(file)["a"], 1);
  expect_no_temporary_files(dir.path());
  expect_error([&] { write_text_file_atomic(dir.path(), "y"); }, ErrorKind::kOutput, "is a folder");
}

TEST(Io, AWriteKeepsTheFilesPermissions) {
  test::TempDir dir;
  const auto file = dir / "labels.csv";
  test::write_file(file, "old");
  std::filesystem::permissions(file, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  write_text_file_atomic(file, "new");
  EXPECT_EQ(test::read_file(file), "new");
  EXPECT_EQ(std::filesystem::status(file).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}

TEST(Io, ASymbolicLinkIsWrittenThroughAndStays) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "real");
  test::write_file(dir / "real" / "out.json", "{}");
  std::filesystem::create_symlink("real/out.json", dir / "link.json");
  write_json_file(dir / "link.json", {{"b", 2}});
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(dir / "link.json")));
  EXPECT_EQ(read_json_file(dir / "real" / "out.json")["b"], 2);
  // A link to a file that does not exist yet creates that file.
  std::filesystem::create_symlink(dir / "real" / "new.json", dir / "dangling.json");
  write_json_file(dir / "dangling.json", {{"c", 3}});
  EXPECT_EQ(read_json_file(dir / "real" / "new.json")["c"], 3);
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(dir / "dangling.json")));
  expect_no_temporary_files(dir.path());
  expect_no_temporary_files(dir / "real");
}

TEST(Io, SpecialFilesAreWrittenIntoNotReplaced) {
  // /dev/null stays a device (as root, renaming over it would have replaced it).
  write_text_file_atomic("/dev/null", "nothing");
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  // A FIFO is written into: its reader gets the bytes, and it stays a FIFO.
  test::TempDir dir;
  const auto fifo = dir / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = test::read_file(fifo); });
  write_text_file_atomic(fifo, "streamed");
  reader.join();
  EXPECT_EQ(received, "streamed");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  // A device that refuses the bytes is an output error naming it, and stays a device.
  if (std::filesystem::exists("/dev/full")) {
    expect_error([] { write_text_file_atomic("/dev/full", std::string(1 << 16, 'x')); }, ErrorKind::kOutput, "/dev/full");
    EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
  }
}

TEST(Csv, AByteOrderMarkIsNotPartOfTheFirstColumnsName) {
  const auto table = CsvTable::parse("\xEF\xBB\xBFname,length_cm\nmug,12\n", "bom.csv");
  ASSERT_TRUE(table.has_column("name"));
  EXPECT_EQ(table.rows()[0].text("name"), "mug");
  EXPECT_EQ(table.rows()[0].line(), 2u);
}

TEST(Io, BadJsonNamesTheFile) {
  test::TempDir dir;
  test::write_file(dir / "bad.json", "{\"a\": ");
  expect_error([&] { read_json_file(dir / "bad.json"); }, ErrorKind::kInput, "bad.json: invalid JSON");
  // A number past double's range is nlohmann's out_of_range, not a parse_error: `plot-training`
  // on a train.json holding one ended as an internal error.
  test::write_file(dir / "huge.json", "{\"lambda\": 1e999}");
  expect_error([&] { read_json_file(dir / "huge.json"); }, ErrorKind::kInput, "huge.json: invalid JSON");
}

TEST(Io, WholeNumbersAreNeverNarrowedIntoRange) {
  using nlohmann::json;
  EXPECT_EQ(json_whole_number(json(3), 0, 5), 3);
  EXPECT_EQ(json_whole_number(json(-2), -5, 5), -2);
  EXPECT_EQ(json_whole_number(json(0), 0, 0), 0);
  // 2^32 + 3 would become 3 as an int; 2^64 - 1 would become -1 as an int64.
  EXPECT_FALSE(json_whole_number(json(4294967299ULL), 0, 5));
  EXPECT_FALSE(json_whole_number(json(18446744073709551615ULL), -5, 5));
  EXPECT_FALSE(json_whole_number(json(6), 0, 5));
  EXPECT_FALSE(json_whole_number(json(-1), 0, 5));
  EXPECT_FALSE(json_whole_number(json(2.0), 0, 5));  // a fraction's type, whatever its value
  EXPECT_FALSE(json_whole_number(json(1e300), 0, 5));
  EXPECT_FALSE(json_whole_number(json("3"), 0, 5));
  EXPECT_FALSE(json_whole_number(json(nullptr), 0, 5));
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
  EXPECT_EQ(exit_code(ErrorKind::kUnavailable), 5);
}

}  // namespace
}  // namespace opapack

namespace opapack {
namespace {

TEST(Base64, KnownEncodingsAndPadding) {
  EXPECT_EQ(base64_encode("Man", 3), "TWFu");
  EXPECT_EQ(base64_encode("Ma", 2), "TWE=");
  EXPECT_EQ(base64_encode("M", 1), "TQ==");
  EXPECT_EQ(base64_decode("TWE="), std::optional<std::string>("Ma"));
  EXPECT_EQ(base64_decode("TWE"), std::optional<std::string>("Ma"));  // unpadded
  EXPECT_EQ(base64_decode(""), std::optional<std::string>(""));
  EXPECT_FALSE(base64_decode("TW=E"));  // padding inside
  EXPECT_FALSE(base64_decode("T"));     // no encoding has 4n + 1 characters
  EXPECT_FALSE(base64_decode("TWE!"));
  EXPECT_FALSE(base64_decode("T==="));
}

RC_GTEST_PROP(Base64, DecodeInvertsEncode, (const std::string& bytes)) {
  RC_ASSERT(base64_decode(base64_encode(bytes.data(), bytes.size())) == std::optional<std::string>(bytes));
}

}  // namespace
}  // namespace opapack

TEST(Paths, AShareHintIsSearchedAfterTheEnvironmentAndBeforeTheProgramsFolder) {
  const char* saved = std::getenv("OPAPACK_MODELS");
  const std::string saved_value = saved ? saved : "";
  ::unsetenv("OPAPACK_MODELS");
  opapack::set_share_hint("/opt/elsewhere/share/opapack");
  auto candidates = opapack::share_candidates("models");
  ASSERT_GE(candidates.size(), 2u);
  EXPECT_EQ(candidates.front(), std::filesystem::path("/opt/elsewhere/share/opapack/models"));
  ::setenv("OPAPACK_MODELS", "/from/environment", 1);
  candidates = opapack::share_candidates("models");
  EXPECT_EQ(candidates[0], std::filesystem::path("/from/environment"));
  EXPECT_EQ(candidates[1], std::filesystem::path("/opt/elsewhere/share/opapack/models"));
  opapack::set_share_hint({});
  EXPECT_EQ(opapack::share_candidates("models").size(), candidates.size() - 1);
  if (saved) {
    ::setenv("OPAPACK_MODELS", saved_value.c_str(), 1);
  } else {
    ::unsetenv("OPAPACK_MODELS");
  }
}
