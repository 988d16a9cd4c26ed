// The checkpoint's record (io/binary_archive.hpp): what is written reads back equal, and a
// record read as something else, or cut short anywhere, is refused, never misread.
#include "io/binary_archive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace millfire::test {
namespace {

ArchiveWriter sample() {
  ArchiveWriter out;
  out.put(42L);
  out.put(2.5);
  out.put(true);
  out.put(std::string("grains"));
  out.put(std::vector<double>{1.0, -0.0, 1e-300});
  out.put(std::vector<std::vector<long>>{{1, 2}, {}, {3}});
  out.put(std::vector<std::string>{"a", ""});
  out.put(std::uint64_t{7});
  return out;
}

TEST(BinaryArchive, ReadsBackWhatWasWritten) {
  ArchiveReader in(sample().bytes());
  EXPECT_EQ(in.get<long>(), 42);
  EXPECT_EQ(in.get<double>(), 2.5);
  EXPECT_TRUE(in.get<bool>());
  EXPECT_EQ(in.get<std::string>(), "grains");
  const auto reals = in.get<std::vector<double>>();
  ASSERT_EQ(reals.size(), 3u);
  EXPECT_TRUE(std::signbit(reals[1]));
  EXPECT_EQ(reals[2], 1e-300);
  EXPECT_EQ((in.get<std::vector<std::vector<long>>>()), (std::vector<std::vector<long>>{{1, 2}, {}, {3}}));
  EXPECT_EQ(in.get<std::vector<std::string>>(), (std::vector<std::string>{"a", ""}));
  EXPECT_EQ(in.get<std::uint64_t>(), 7u);
  EXPECT_TRUE(in.at_end());
}

TEST(BinaryArchive, RefusesAnotherKindOrLength) {
  ArchiveReader as_int(sample().bytes());
  EXPECT_THROW(as_int.get<int>(), ArchiveCorrupt);  // a long was written
  ArchiveReader as_doubles(sample().bytes());
  as_doubles.get<long>();
  EXPECT_THROW(as_doubles.get<std::vector<double>>(), ArchiveCorrupt);  // a double was written
}

TEST(BinaryArchive, RefusesARecordCutShortAnywhere) {
  const std::string bytes = sample().bytes();
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    ArchiveReader in(bytes.substr(0, cut));
    auto read_all = [&] {
      in.get<long>();
      in.get<double>();
      in.get<bool>();
      in.get<std::string>();
      in.get<std::vector<double>>();
      in.get<std::vector<std::vector<long>>>();
      in.get<std::vector<std::string>>();
      in.get<std::uint64_t>();
    };
    EXPECT_THROW(read_all(), ArchiveCorrupt) << "cut at " << cut;
  }
}

}  // namespace
}  // namespace millfire::test
