// Program binaries on disk: a round trip, misses for another key or a damaged file, and a program that a
// second context builds from the file; a dart sequence read back equals the one built.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "host/binary_cache.hpp"
#include "host/program_cache.hpp"
#include "pipeline/dart_set.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

namespace fs = std::filesystem;

const std::string kOptions = "-DSAMPLE=uchar -DCHANNELS=3 -DSAMPLE_SCALE=1.0f";

struct TemporaryFolder {
  TemporaryFolder() : path(fs::temp_directory_path() / ("pastel-cache-" + std::to_string(Fresh().seed()))) {
    fs::remove_all(path);
  }
  ~TemporaryFolder() { fs::remove_all(path); }
  fs::path path;
};

TEST(BinaryCache, KeepsABinaryUnderItsExactKey) {
  TemporaryFolder folder;
  const BinaryCache cache(folder.path.string());
  const std::vector<unsigned char> binary{1, 2, 3, 250, 0, 7};
  EXPECT_FALSE(cache.load("device\nsource").has_value());
  cache.store("device\nsource", binary);
  ASSERT_TRUE(cache.load("device\nsource").has_value());
  EXPECT_EQ(*cache.load("device\nsource"), binary);
  EXPECT_FALSE(cache.load("device\nsource ").has_value());
  EXPECT_FALSE(BinaryCache("").load("device\nsource").has_value());
}

TEST(BinaryCache, ADamagedFileIsAMiss) {
  TemporaryFolder folder;
  const BinaryCache cache(folder.path.string());
  cache.store("key", {9, 9, 9});
  for (const auto& entry : fs::directory_iterator(folder.path)) {
    std::ofstream(entry.path(), std::ios::binary | std::ios::trunc) << "short";
  }
  EXPECT_FALSE(cache.load("key").has_value());
}

TEST(BinaryCache, ASecondContextBuildsTheProgramFromDisk) {
  TemporaryFolder folder;
  const compute::device device = runtime().device();
  {
    compute::context context(device);
    ProgramCache programs(context, BinaryCache(folder.path.string()));
    programs.program("load.cl", kOptions);
  }
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(folder.path)) files += entry.path().extension() == ".bin";
  EXPECT_EQ(files, 1u);
  compute::context context(device);
  ProgramCache programs(context, BinaryCache(folder.path.string()));
  auto& program = programs.program("load.cl", kOptions);
  // Built from the binary: the program has no source to show.
  EXPECT_TRUE(program.source().empty());
  EXPECT_NO_THROW(programs.kernel("load.cl", "decode_image", kOptions));
}

TEST(BinaryCache, ADartSequenceReadBackIsTheOneBuilt) {
  TemporaryFolder folder;
  const BinaryCache disk(folder.path.string());
  Fresh fresh;
  const int count = fresh.integer(10, 300);
  const auto built = progressive_poisson_sequence(count, 64.0f, fresh.seed());
  EXPECT_EQ(cached_poisson_sequence(count, 64, fresh.seed(), disk), built);  // built and stored
  ASSERT_FALSE(fs::is_empty(folder.path));
  EXPECT_EQ(cached_poisson_sequence(count, 64, fresh.seed(), disk), built);  // read back
  EXPECT_NE(cached_poisson_sequence(count, 64, fresh.seed() + 1, disk), built);
}

}  // namespace
}  // namespace pastel::test
