// Program binaries on disk: a round trip, misses for another key or a damaged file, and a program that a
// second context builds from the file; a dart sequence read back equals the one built.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "host/binary_cache.hpp"
#include "host/error.hpp"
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

// Every kind of damage reads as a miss and removes the file, so the next store writes a good one.
TEST(BinaryCache, ADamagedFileIsAMissAndIsReplaced) {
  TemporaryFolder folder;
  const BinaryCache cache(folder.path.string());
  const std::vector<unsigned char> binary{9, 8, 7, 6, 5, 4, 3, 2, 1};
  const auto only_file = [&] { return fs::directory_iterator(folder.path)->path(); };
  const std::vector<std::pair<std::string, std::function<void(const fs::path&)>>> damages{
      {"truncated", [](const fs::path& file) { fs::resize_file(file, fs::file_size(file) - 3); }},
      {"same length, one byte flipped", [](const fs::path& file) {
         std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
         f.seekp(-2, std::ios::end);
         f.put('\x7f');
       }},
      {"grown", [](const fs::path& file) { std::ofstream(file, std::ios::binary | std::ios::app) << "tail"; }},
      {"another format", [](const fs::path& file) { std::ofstream(file, std::ios::binary | std::ios::trunc) << "short"; }}};
  for (const auto& [what, damage] : damages) {
    cache.store("key", binary);
    damage(only_file());
    EXPECT_FALSE(cache.load("key").has_value()) << what;
    EXPECT_TRUE(fs::is_empty(folder.path)) << what << ": the damaged file is removed";
    cache.store("key", binary);
    EXPECT_EQ(cache.load("key"), binary) << what;
  }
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

// A claim is held by one holder at a time (flock: another open file, as in another process, is refused it
// without waiting), and is free again once released; a disabled cache, a link or a FIFO at the lock's
// path hold none and never block.
TEST(BinaryCache, AClaimIsHeldByOneHolderAtATime) {
  TemporaryFolder folder;
  const BinaryCache cache(folder.path.string());
  const std::string key = "device\n" + std::to_string(Fresh().seed());
  fs::path lock;
  {
    const auto first = cache.claim(key, BinaryCache::Wait::Yes);
    ASSERT_TRUE(first.held());
    for (const auto& entry : fs::directory_iterator(folder.path)) lock = entry.path();  // the only file yet
    EXPECT_FALSE(cache.claim(key, BinaryCache::Wait::No).held());
    EXPECT_TRUE(cache.claim(key + " other", BinaryCache::Wait::No).held());
  }
  EXPECT_TRUE(cache.claim(key, BinaryCache::Wait::No).held());
  EXPECT_FALSE(BinaryCache(std::string()).claim(key, BinaryCache::Wait::Yes).held());
  ASSERT_FALSE(lock.empty());
  fs::remove(lock);
  fs::create_symlink(folder.path / "elsewhere", lock);
  EXPECT_FALSE(cache.claim(key, BinaryCache::Wait::Yes).held());
  EXPECT_FALSE(fs::exists(folder.path / "elsewhere"));
  fs::remove(lock);
  ASSERT_EQ(::mkfifo(lock.c_str(), 0644), 0);
  EXPECT_FALSE(cache.claim(key, BinaryCache::Wait::Yes).held());
}

// build_unless_claimed stores a missing program, and leaves one alone that another process has claimed.
TEST(ProgramCache, BuildsAheadUnlessAnotherProcessClaimedTheProgram) {
  TemporaryFolder folder;
  compute::context context(runtime().device());
  ProgramCache programs(context, BinaryCache(folder.path.string()));
  const ProgramKey load{"load.cl", kOptions};
  EXPECT_TRUE(programs.missing(load));
  programs.build_unless_claimed(load);
  EXPECT_FALSE(programs.missing(load));
  EXPECT_EQ(programs.builds(), 0u) << "built ahead, not kept";
  fs::path binary;
  for (const auto& entry : fs::directory_iterator(folder.path)) {
    if (entry.path().extension() == ".bin") binary = entry.path();
  }
  ASSERT_FALSE(binary.empty());
  fs::remove(binary);
  EXPECT_TRUE(programs.missing(load));
  {
    // The claim as another process holds it: the lock file beside the binary, locked through its own open.
    const int other = ::open((binary.string() + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(other, 0);
    ASSERT_EQ(::flock(other, LOCK_EX), 0);
    programs.build_unless_claimed(load);
    EXPECT_TRUE(programs.missing(load));
    ::close(other);
  }
  programs.build_unless_claimed(load);
  EXPECT_FALSE(programs.missing(load));
  EXPECT_NO_THROW(programs.kernel(load, "decode_image"));
  EXPECT_EQ(programs.compiled(), 0u) << "loaded from what was built ahead";
}

// preload() loads, on a thread of its own, the programs that are on disk: program() then takes them from it
// (loaded, not compiled, and their kernels run, though the files are gone by then); one not on disk is
// compiled when asked, as without a preload. A cache may go while a preload is in progress.
TEST(ProgramCache, PreloadsWhatIsOnDiskAndCompilesTheRestWhenAsked) {
  TemporaryFolder folder;
  compute::context context(runtime().device());
  const ProgramKey load{"load.cl", kOptions};
  const ProgramKey sharp_lic{"lic.cl", "-DSHARP_BOUNDARIES"};
  const ProgramKey not_on_disk{"etf.cl", kOptions};
  {
    ProgramCache ahead(context, BinaryCache(folder.path.string()));
    ahead.build_unless_claimed(load);
    ahead.build_unless_claimed(sharp_lic);
  }
  {
    ProgramCache gone_at_once(context, BinaryCache(folder.path.string()));
    gone_at_once.preload({load, sharp_lic});
  }
  ProgramCache programs(context, BinaryCache(folder.path.string()));
  programs.preload({sharp_lic, not_on_disk, load});
  programs.preload({});  // waits for the first
  EXPECT_EQ(programs.builds(), 0u) << "nothing is taken before it is asked for";
  fs::remove_all(folder.path);
  EXPECT_NO_THROW(programs.kernel(load, "decode_image"));
  EXPECT_NO_THROW(programs.kernel(sharp_lic, "line_integral_convolution"));
  EXPECT_EQ(programs.loaded(), 2u);
  EXPECT_EQ(programs.compiled(), 0u);
  EXPECT_TRUE(programs.program(load.file, load.options).source().empty()) << "built from the binary";
  EXPECT_NO_THROW(programs.kernel(not_on_disk, "sobel"));
  EXPECT_EQ(programs.compiled(), 1u);
  programs.preload({load, not_on_disk});  // all in memory: nothing to load
  EXPECT_EQ(programs.builds(), 3u);
}

// Files the renders run together and build without options are one program; any options make a file a
// program of its own.
TEST(ProgramCache, FilesTheRendersRunTogetherShareOneProgram) {
  compute::context context(runtime().device());
  ProgramCache programs(context, BinaryCache(std::string()));
  programs.kernel("etf.cl", "sobel");
  programs.kernel("segment.cl", "edge_keys");
  programs.kernel("load.cl", "decode_image");
  programs.kernel("paper.cl", "paper_height");
  programs.kernel("scan.cl", "scan_blocks");
  programs.kernel("directions.cl", "stroke_directions");
  programs.kernel("lic.cl", "line_integral_convolution");
  EXPECT_EQ(programs.builds(), 1u);
  programs.kernel("detail.cl", "detail_mask");
  programs.kernel("auto_regions.cl", "pixel_features");
  EXPECT_EQ(programs.builds(), 2u);
  programs.kernel("etf.cl", "sobel", kOptions);
  programs.kernel("lic.cl", "line_integral_convolution", "-DSHARP_BOUNDARIES");
  EXPECT_EQ(programs.builds(), 4u);
  EXPECT_THROW(programs.kernel("load.cl", "no_such_kernel"), Error);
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
