// The command-line tool as a user meets it: good renders, listings, and every kind of bad input giving a
// one-line error, a non-zero exit and no output file.
#include <gtest/gtest.h>
#include <sched.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "pastel/version.hpp"

namespace {

namespace fs = std::filesystem;

// The cores this process may run on (taskset, a container's cpuset), as the tool counts them before it starts
// a helper.
int usable_cores() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  return ::sched_getaffinity(0, sizeof(allowed), &allowed) == 0 ? CPU_COUNT(&allowed) : 1;
}

struct Result {
  int status;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pastel-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A small synthesized photo keeps every render quick.
    cv::Mat photo(48, 64, CV_8UC3);
    for (int y = 0; y < photo.rows; ++y)
      for (int x = 0; x < photo.cols; ++x) photo.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 4, y * 5, (x + y) * 2);
    cv::imwrite(path("photo.png"), photo);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // `environment`: `env` arguments for the tool's process (NAME=value, -u NAME).
  Result run(const std::string& arguments, const std::string& environment = "") const {
    const std::string out = path("stdout.txt"), err = path("stderr.txt");
    const std::string command = (environment.empty() ? "" : "env " + environment + " ") + std::string(PASTEL_CLI) + " " +
                                arguments + " >" + out + " 2>" + err;
    const int raw = std::system(command.c_str());
    const auto slurp = [](const std::string& file) {
      std::ifstream in(file);
      std::stringstream text;
      text << in.rdbuf();
      return text.str();
    };
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  }

  // A refused command: non-zero, one line on stderr, and nothing left in the folder but what was there.
  void expect_refused(const std::string& arguments, const std::string& reason, const std::string& environment = "") {
    std::set<std::string> before;
    for (const auto& entry : fs::directory_iterator(dir_)) before.insert(entry.path().filename().string());
    const auto result = run(arguments, environment);
    EXPECT_NE(result.status, 0) << arguments;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << arguments << ": " << result.err;
    EXPECT_NE(result.err.find(reason), std::string::npos) << arguments << ": " << result.err;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const auto name = entry.path().filename().string();
      if (name == "stdout.txt" || name == "stderr.txt") continue;
      EXPECT_TRUE(before.count(name)) << arguments << " left " << name;
    }
  }

  fs::path dir_;
};

TEST_F(Cli, RendersTheBundledSampleAndLeavesTheInputAlone) {
  const std::string sample = std::string(PASTEL_EXAMPLES) + "/coffee.png";
  const auto before = fs::last_write_time(sample);
  const auto size = fs::file_size(sample);
  const auto result = run("render " + sample + " -o " + path("coffee-pastel.png") + " -S 10 --profile " + path("p.json"));
  ASSERT_EQ(result.status, 0) << result.err;
  const cv::Mat out = cv::imread(path("coffee-pastel.png"));
  EXPECT_EQ(out.cols, 600);
  EXPECT_EQ(out.rows, 400);
  EXPECT_EQ(fs::last_write_time(sample), before);
  EXPECT_EQ(fs::file_size(sample), size);
  std::ifstream profile(path("p.json"));
  const auto json = nlohmann::json::parse(profile);
  EXPECT_TRUE(json.contains("device"));
  EXPECT_GT(json.at("total_ms").get<double>(), 0.0);
  std::set<std::string> names;
  for (const auto& stage : json.at("stages")) {
    names.insert(stage.at("name").get<std::string>());
    EXPECT_GE(stage.at("ms").get<double>(), 0.0);
  }
  for (const char* name : {"load", "etf", "segment-blur", "segment-edges", "segment-sort", "segment-union-find",
                           "segment-regions", "region-directions", "darts", "bold-noise", "color-coordination",
                           "thick-filter", "paper", "composite"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
}

std::string file_bytes(const std::string& name);

// Two PoCL devices of one kind, whatever the suite runs under.
const char* const kTwoDevices = "POCL_DEVICES='pthread pthread'";

TEST_F(Cli, RendersOnTwoDevicesTheSamePictureAsOnOneAndTracesBoth) {
  for (const char* style : {"pastel", "pencil", "colored-pencil"}) {
    const std::string photo = path("photo.png"), style_option = std::string(" --style ") + style;
    // Pastel's automatic strokes analyse the photo first; their stages are placed under their own names.
    const bool analysed = std::string(style) == "pastel";
    ASSERT_EQ(run("render " + photo + " -o " + path("one.png") + " --device 0" + style_option, kTwoDevices).status, 0);
    const auto two = run("render " + photo + " -o " + path("two.png") + " --device 0,1 --place etf=1" +
                             (analysed ? ",auto-etf=0,auto-segment-regions=1,thick-filter-1=0" : "") + " --profile " +
                             path("p.json") + style_option,
                         kTwoDevices);
    ASSERT_EQ(two.status, 0) << two.err;
    EXPECT_EQ(file_bytes(path("one.png")), file_bytes(path("two.png"))) << style;
    std::ifstream profile(path("p.json"));
    const auto json = nlohmann::json::parse(profile);
    ASSERT_EQ(json.at("devices").size(), 2u);
    std::set<int> stage_devices;
    int analysed_stages = 0;
    for (const auto& stage : json.at("stages")) {
      stage_devices.insert(stage.at("device_index").get<int>());
      const auto name = stage.at("name").get<std::string>();
      if (name == "etf" || name == "auto-segment-regions") {
        EXPECT_EQ(stage.at("device_index"), 1) << name;
      }
      if (name == "auto-etf" || name == "thick-filter-1") {
        EXPECT_EQ(stage.at("device_index"), 0) << name;
      }
      // Over two devices each layer's filter is a stage of its own.
      EXPECT_NE(name, "thick-filter");
      analysed_stages += name.rfind("auto-", 0) == 0 ? 1 : 0;
    }
    EXPECT_EQ(analysed_stages > 0, analysed) << style;
    EXPECT_EQ(stage_devices.size(), 2u) << style;
    EXPECT_FALSE(json.at("transfers").empty());
    // Chrome trace events: complete spans on the host's lane and on each device's, lanes named.
    std::set<int> lanes;
    std::size_t named = 0;
    for (const auto& event : json.at("traceEvents")) {
      if (event.at("ph") == "M") ++named;
      if (event.at("ph") != "X") continue;
      lanes.insert(event.at("tid").get<int>());
      EXPECT_GE(event.at("dur").get<double>(), 0.0);
    }
    EXPECT_EQ(named, 3u);
    EXPECT_EQ(lanes, (std::set<int>{0, 1, 2})) << style;
    fs::remove(path("p.json"));
  }
}

TEST_F(Cli, RefusesBadDeviceListsAndPlacements) {
  const std::string render = "render " + path("photo.png") + " -o " + path("out.png");
  expect_refused(render + " --device 0,0", "--device '0,0': '0,0' names device", kTwoDevices);
  expect_refused(render + " --device 0,", "has an empty entry", kTwoDevices);
  expect_refused(render + " --device 0,7", "--device '0,7': device index 7 is out of range", kTwoDevices);
  expect_refused(render + " --device 0,1 --place nope=1", "--place: style pastel has no stage 'nope' (its stages:", kTwoDevices);
  expect_refused(render + " --style pencil --place thick-filter=0", "style pencil has no stage 'thick-filter'", kTwoDevices);
  // The automatic strokes' analysis runs only where they are chosen.
  expect_refused(render + " --style pencil --place auto-etf=0", "style pencil has no stage 'auto-etf'", kTwoDevices);
  expect_refused(render + " --preset building --place auto-etf=0", "style pastel has no stage 'auto-etf'", kTwoDevices);
  expect_refused(render + " --place etf", "--place takes STAGE=DEVICE entries", kTwoDevices);
  expect_refused(render + " --place =0", "--place takes STAGE=DEVICE entries", kTwoDevices);
  expect_refused(render + " --place etf=9", "--place 'etf=9': device index 9 is out of range", kTwoDevices);
  expect_refused(render + " --device 0 --place etf=1", "--place 'etf=1': device '", kTwoDevices);
  expect_refused(render + " --device 0,1 --place etf=0,etf=1", "--place names stage 'etf' twice", kTwoDevices);
}

TEST_F(Cli, DumpsEveryStageWithLabelsAs16Bit) {
  const auto result = run("render " + path("photo.png") + " -o " + path("out.png") + " --dump-stages " + path("dump"));
  ASSERT_EQ(result.status, 0) << result.err;
  const cv::Mat labels = cv::imread(path("dump/labels.png"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(labels.depth(), CV_16U);
  for (const char* name : {"etf.png", "direction.png", "boundaries.png", "noise-0-density.png", "noise-1-color.png",
                           "filtered-0-density.png", "filtered-1-color.png", "paper.png", "picture.png"}) {
    EXPECT_TRUE(fs::exists(path("dump/") + name)) << name;
  }
}

TEST_F(Cli, RendersEveryStyleAndDumpsItsStages) {
  for (const char* style : {"pastel", "pencil", "pencil-classic", "charcoal", "colored-pencil"}) {
    const auto result = run("render " + path("photo.png") + " -o " + path(std::string(style) + ".png") + " --style " +
                            style + " --dump-stages " + path(std::string("dump-") + style));
    ASSERT_EQ(result.status, 0) << style << ": " << result.err;
    EXPECT_EQ(cv::imread(path(std::string(style) + ".png")).cols, 64) << style;
  }
  for (const char* source : {"regions", "both"}) {
    const auto result = run("render " + path("photo.png") + " -o " + path("p.png") + " --style pencil --outline-source " + source);
    EXPECT_EQ(result.status, 0) << source << ": " << result.err;
  }
  for (const char* name : {"pencil-noise.png", "direction.png", "lic.png", "outlines.png", "labels.png",
                           "pencil-layer-0-density.png", "paper.png", "picture.png"}) {
    EXPECT_TRUE(fs::exists(path("dump-pencil/") + name)) << name;
  }
  EXPECT_TRUE(fs::exists(path("dump-charcoal/noise-0-density.png")));
  EXPECT_FALSE(fs::exists(path("dump-charcoal/noise-1-density.png"))) << "charcoal has one layer";
}

// Damaged caches are found and rebuilt: program binaries corrupted in place (same length) or cut short, and
// PoCL's own bitcode and shared objects cut short (PoCL aborts on those when it loads them) or overwritten
// in place. The same picture, exit 0, nothing printed. A run that compiles nothing leaves PoCL's
// manifest as it was (it reads only the files whose time changed, and writes nothing when none did).
// With empty caches a render starts `pastel build-programs` beside it, which compiles from the last program
// the render needs while the render compiles from the first: each program is compiled once, the render
// loads what the helper stored, and the picture is the one a render alone draws.
TEST_F(Cli, ColdRenderCompilesBesideAHelperProcess) {
  if (usable_cores() < 2) GTEST_SKIP() << "one core this process may run on: the render starts no helper";
  std::map<std::string, nlohmann::json> programs;
  std::map<std::string, std::string> pictures;
  std::map<std::string, std::set<std::string>> stored;
  for (const std::string mode : {"alone", "helped"}) {
    const std::string cache = path("cache-" + mode);
    const std::string environment = "-u POCL_CACHE_DIR -u PASTEL_BUILD_HELPER PASTEL_CACHE_DIR=" + cache +
                                    (mode == "alone" ? " PASTEL_BUILD_HELPER=off" : "");
    const auto result = run("render " + path("photo.png") + " --style pencil -o " + path(mode + ".png") +
                                " --profile " + path(mode + ".json"),
                            environment);
    ASSERT_EQ(result.status, 0) << result.err;
    EXPECT_EQ(result.err, "");
    std::ifstream profile(path(mode + ".json"));
    programs[mode] = nlohmann::json::parse(profile).at("programs");
    std::ifstream picture(path(mode + ".png"), std::ios::binary);
    pictures[mode] = std::string(std::istreambuf_iterator<char>(picture), std::istreambuf_iterator<char>());
    for (const auto& entry : fs::directory_iterator(cache)) {
      EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
      if (entry.path().extension() == ".bin") stored[mode].insert(entry.path().filename().string());
    }
  }
  EXPECT_EQ(stored["helped"], stored["alone"]);
  const auto total = programs["alone"].at("compiled").get<std::size_t>();
  EXPECT_GE(total, 3u);
  EXPECT_EQ(programs["alone"].at("loaded"), 0);
  const auto compiled = programs["helped"].at("compiled").get<std::size_t>();
  const auto loaded = programs["helped"].at("loaded").get<std::size_t>();
  EXPECT_EQ(compiled + loaded, total);
  EXPECT_GE(compiled, 1u) << "the render compiles the first programs it needs itself";
  EXPECT_GE(loaded, 1u) << "the helper compiled none of the render's programs";
  EXPECT_EQ(pictures["helped"], pictures["alone"]);
}

// The hidden helper command takes only what a stage builds with: -D words reach the driver, nothing else.
TEST_F(Cli, BuildProgramsRefusesOptionsNoStageBuildsWith) {
  const std::string environment = "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + path("cache");
  for (const std::string program : {"etf.cl|-D", "etf.cl|-I", "etf.cl|-DX=1 -D", "etf.cl|-DX=$(touch x)", "etf.cl"}) {
    const auto result =
        run("build-programs --for-version " PASTEL_VERSION_STRING " --device 0 -- '" + program + "'", environment);
    EXPECT_EQ(result.status, 1) << program;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(result.err.rfind("pastel: error: build-programs", 0), 0u) << result.err;
  }
  // Options of 40 KB (std::regex's matcher had recursed out of its stack on them): checked, then refused or taken.
  std::string many;
  for (int i = 0; i < 10000; ++i) many += " -DA";
  const std::string build = "build-programs --for-version " PASTEL_VERSION_STRING " --device 0 -- ";
  const auto long_bad = run(build + "'etf.cl|" + many + " -D'", environment);
  EXPECT_EQ(long_bad.status, 1) << long_bad.err.substr(0, 200);
  const auto long_good = run(build + "'nosuch.cl|" + many + "'", environment);
  EXPECT_EQ(long_good.status, 1);
  EXPECT_NE(long_good.err.find("no embedded kernel file named 'nosuch.cl'"), std::string::npos)
      << long_good.err.substr(0, 200);
  const auto empty = run(build + "'nosuch.cl|'", environment);
  EXPECT_EQ(empty.status, 1);
  EXPECT_NE(empty.err.find("no embedded kernel file named 'nosuch.cl'"), std::string::npos) << empty.err;
  // Started by a library of another version, whose kernels may differ: it builds nothing.
  const std::string fresh = "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + path("fresh-cache");
  const auto binaries = [&] {
    std::error_code error;
    int count = 0;
    for (const auto& entry : fs::recursive_directory_iterator(path("fresh-cache"), error))
      count += entry.path().extension() == ".bin";
    return count;
  };
  const auto other = run("build-programs --for-version 0.0.1 --device 0 -- 'etf.cl|'", fresh);
  EXPECT_EQ(other.status, 0) << other.err;
  EXPECT_EQ(binaries(), 0);
  const auto same = run("build-programs --for-version " PASTEL_VERSION_STRING " --device 0 -- 'etf.cl|'", fresh);
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_EQ(binaries(), 1);
}

TEST_F(Cli, RebuildsDamagedProgramAndPoclCaches) {
  const std::string cache = path("cache");
  const std::string environment = "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + cache;
  const std::string render = "render " + path("photo.png") + " --style pencil -o ";
  const auto first = run(render + path("first.png"), environment);
  ASSERT_EQ(first.status, 0) << first.err;
  std::size_t binaries = 0, pocl_files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(cache)) {
    if (!entry.is_regular_file()) continue;
    const auto size = entry.file_size();
    const auto extension = entry.path().extension();
    if (extension == ".bin" && ++binaries % 2 == 1) {
      std::fstream file(entry.path(), std::ios::binary | std::ios::in | std::ios::out);
      file.seekg(static_cast<std::streamoff>(size - 1));
      const char last = static_cast<char>(file.get());
      file.seekp(static_cast<std::streamoff>(size - 1));
      file.put(static_cast<char>(last ^ 0x5a));
    } else if (extension == ".bin") {
      fs::resize_file(entry.path(), size / 2);
    } else if (extension == ".so" || extension == ".bc") {
      ++pocl_files;
      fs::resize_file(entry.path(), std::min<std::uintmax_t>(size, 100));
    }
  }
  ASSERT_GE(binaries, 2u);
  ASSERT_GE(pocl_files, 2u) << "PoCL's cache is under the tool's own";
  const auto again = run(render + path("again.png"), environment);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.err, "");
  const auto bytes = [](const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(path("again.png")), bytes(path("first.png")));
  const std::string manifest = cache + "/pocl/pastel-manifest";
  const auto listed = bytes(manifest);
  const auto written = fs::last_write_time(manifest);
  ASSERT_EQ(run(render + path("third.png"), environment).status, 0);
  EXPECT_EQ(fs::last_write_time(manifest), written);
  EXPECT_EQ(bytes(manifest), listed);
  // PoCL's shared objects overwritten in place at their length: a new time, so the run reads them and finds
  // their checksums changed.
  for (const auto& entry : fs::recursive_directory_iterator(cache + "/pocl")) {
    if (entry.path().extension() != ".so") continue;
    std::fstream file(entry.path(), std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(static_cast<std::streamoff>(entry.file_size() / 2));
    file.write(std::string(256, '\x5a').data(), 256);
  }
  const auto overwritten = run(render + path("fourth.png"), environment);
  EXPECT_EQ(overwritten.status, 0) << overwritten.err;
  EXPECT_EQ(bytes(path("fourth.png")), bytes(path("first.png")));
}

// An image too large for the memory this run may use is refused from its header, before it is decoded: a
// PNG that declares 30000 x 30000 pixels (its pixel data cut short, as nothing reads it).
// SIGTERM while the outputs are written (caught the moment a temporary appears, so mostly during its write
// and fsync): the output is the old file or the whole new one, and no hidden temporary or backup is left.
TEST_F(Cli, AnInterruptedWriteLeavesTheOldOutputOrTheNewOneAndNothingElse) {
  cv::Mat photo(900, 1200, CV_8UC3);
  cv::randu(photo, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::imwrite(path("big.png"), photo);
  const std::string output = path("out.tif"), old_bytes = "an earlier picture";
  const std::string tool = PASTEL_CLI, input = path("big.png");
  ASSERT_EQ(run("render " + input + " -o " + output + " --style pencil").status, 0);  // warm caches
  int interrupted = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const bool replacing = trial % 2 == 1;
    fs::remove(output);
    if (replacing) std::ofstream(output) << old_bytes;
    std::vector<std::string> words{tool, "render", input, "-o", output, "--style", "pencil"};
    std::vector<char*> argv;
    for (auto& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    const auto seen_temporary = [&] {
      for (const auto& entry : fs::directory_iterator(dir_))
        if (entry.path().filename().string().rfind(".pastel-new-", 0) == 0) return true;
      return false;
    };
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (!seen_temporary()) continue;
      ::kill(pid, SIGTERM);
      ASSERT_EQ(::waitpid(pid, &status, 0), pid);
      break;
    }
    if (WIFSIGNALED(status)) ++interrupted;
    std::vector<fs::path> left;
    for (const auto& entry : fs::directory_iterator(dir_))
      if (entry.path().filename().string().rfind(".pastel-", 0) == 0) left.push_back(entry.path());
    for (const auto& file : left) {
      ADD_FAILURE() << "trial " << trial << " left " << file;
      fs::remove(file);  // the next trial must not take it for its own
    }
    if (WIFSIGNALED(status) && replacing) {
      // The old file, or (the signal came after the last rename) the whole new picture.
      if (file_bytes(output) != old_bytes) {
        EXPECT_EQ(cv::imread(output, cv::IMREAD_UNCHANGED).cols, 1200) << trial;
      }
    } else if (WIFSIGNALED(status)) {
      if (fs::exists(output)) {
        EXPECT_EQ(cv::imread(output, cv::IMREAD_UNCHANGED).cols, 1200) << trial;
      }
    } else {
      EXPECT_EQ(WEXITSTATUS(status), 0) << trial;
      EXPECT_EQ(cv::imread(output, cv::IMREAD_UNCHANGED).cols, 1200) << trial;
    }
  }
  EXPECT_GE(interrupted, 3) << "the signal came after the tool had finished in most trials: nothing was tested";
}

TEST_F(Cli, RefusesAnImageTooLargeForMemoryFromItsHeader) {
  const auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  std::ofstream(path("huge.png"), std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << be32(13) << "IHDR" << be32(30000)
                                                    << be32(30000) << std::string("\x08\x00\x00\x00\x00", 5) << be32(0);
  expect_refused("render " + path("huge.png") + " -o " + path("out.png"), "30000x30000 pixels would need about");
  // Every style, and a small run against a lowered device limit.
  expect_refused("render " + path("huge.png") + " -o " + path("out.png") + " --style pencil", "for pencil, more than");
  expect_refused("render " + path("photo.png") + " -o " + path("out.png") + " --device-memory-limit 0.5", "64x48 pixels would need");
}

// Images read as viewers show them: a JPEG whose EXIF orientation says "rotate 90 degrees" (a portrait phone
// photo) renders upright, and one cut short (libjpeg would fill it with grey) is refused.
TEST_F(Cli, ReadsJpegsAsTheyAreMeantAndRefusesDamagedOnes) {
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::imread(path("photo.png")), jpeg));
  // APP1 "Exif": a big-endian TIFF header and one directory entry, Orientation (0x0112) = 6.
  const std::vector<unsigned char> exif{0xff, 0xe1, 0x00, 0x22, 'E', 'x', 'i', 'f', 0, 0, 'M', 'M', 0, 42, 0, 0, 0, 8,
                                        0, 1, 0x01, 0x12, 0, 3, 0, 0, 0, 1, 0, 6, 0, 0, 0, 0, 0, 0};
  std::vector<unsigned char> rotated(jpeg.begin(), jpeg.begin() + 2);
  rotated.insert(rotated.end(), exif.begin(), exif.end());
  rotated.insert(rotated.end(), jpeg.begin() + 2, jpeg.end());
  std::ofstream(path("portrait.jpg"), std::ios::binary).write(reinterpret_cast<const char*>(rotated.data()), static_cast<std::streamsize>(rotated.size()));
  const auto result = run("render " + path("portrait.jpg") + " -o " + path("portrait.png") + " --style pencil");
  ASSERT_EQ(result.status, 0) << result.err;
  const auto picture = cv::imread(path("portrait.png"));
  EXPECT_EQ(picture.cols, 48);
  EXPECT_EQ(picture.rows, 64);
  std::ofstream(path("cut.jpg"), std::ios::binary).write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size() * 4 / 5));
  expect_refused("render " + path("cut.jpg") + " -o " + path("cut.png"), "is a damaged JPEG (Premature end of JPEG file)");
}

// PNG and JPEG photos go through libpng and libjpeg and the picture out through libpng: OpenCV's imgcodecs
// (GDAL, GDCM and a hundred libraries more in Debian's build) is never loaded; a BMP loads it, through the
// tool's codec module, and draws the same picture.
TEST_F(Cli, LoadsOpenCvsCodecsOnlyForImageTypesItsOwnReadersLeave) {
  const cv::Mat photo = cv::imread(path("photo.png"));
  ASSERT_TRUE(cv::imwrite(path("photo.bmp"), photo));
  ASSERT_TRUE(cv::imwrite(path("photo.jpg"), photo));
  for (const std::string name : {"photo.png", "photo.jpg"}) {
    const auto own = run("render " + path(name) + " --style pencil -o " + path(name + ".png"), "LD_DEBUG=files");
    ASSERT_EQ(own.status, 0) << own.err;
    EXPECT_EQ(own.err.find("libopencv_imgcodecs"), std::string::npos) << name;
    EXPECT_EQ(own.err.find("libpastel-opencv-codecs"), std::string::npos) << name;
  }
  const auto bmp = run("render " + path("photo.bmp") + " --style pencil -o " + path("bmp.png"), "LD_DEBUG=files");
  ASSERT_EQ(bmp.status, 0) << bmp.err;
  EXPECT_NE(bmp.err.find("libpastel-opencv-codecs"), std::string::npos);
  EXPECT_NE(bmp.err.find("libopencv_imgcodecs"), std::string::npos);
  EXPECT_EQ(file_bytes(path("bmp.png")), file_bytes(path("photo.png.png")));
}

// The output's bit depth follows its extension whatever the letters' case: TIFF 16-bit, the others 8-bit.
TEST_F(Cli, WritesTheBitDepthItsExtensionNamesInAnyCase) {
  for (const auto& [name, depth] : std::vector<std::pair<std::string, int>>{
           {"a.tif", CV_16U}, {"b.TIF", CV_16U}, {"c.Tiff", CV_16U}, {"d.PNG", CV_8U}, {"e.png", CV_8U}, {"f.JPG", CV_8U}}) {
    const auto result = run("render " + path("photo.png") + " -o " + path(name) + " --style pencil");
    ASSERT_EQ(result.status, 0) << name << ": " << result.err;
    const cv::Mat written = cv::imread(path(name), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(written.empty()) << name;
    EXPECT_EQ(written.depth(), depth) << name;
  }
}

TEST_F(Cli, ColoredPencilTakesPalettesHatchingBoundariesAndUserPairs) {
  std::ofstream(path("garden.gpl")) << "GIMP Palette\nName: garden\n255 0 0 poppy\n0 128 0 leaf\n250 220 40 sun\n";
  for (const std::string& extra : std::vector<std::string>{"--palette basic-12 --hatch-angle 0",
                                                            "--palette " + path("garden.gpl") + " --boundaries sharp",
                                                            "--km-mode thickness --transparency 0.2,0.5,0.8 --fit-gamut",
                                                            "--lines 0.6", "--hue-prior 0", "--hue-prior 4"}) {
    const auto result = run("render " + path("photo.png") + " -o " + path("cp.png") + " --style colored-pencil " + extra);
    EXPECT_EQ(result.status, 0) << extra << ": " << result.err;
  }
  cv::Mat map(48, 64, CV_8UC3, cv::Scalar(0, 0, 255));
  cv::imwrite(path("map.png"), map);
  std::ofstream(path("pair.json")) << R"({"#ff0000": {"pencils": ["crimson", "lemon yellow"]}})";
  const auto paired = run("render " + path("photo.png") + " -o " + path("cp2.png") + " --style colored-pencil --regions " +
                          path("map.png") + " --region-presets " + path("pair.json"));
  EXPECT_EQ(paired.status, 0) << paired.err;
  std::ofstream(path("badpair.json")) << R"({"#ff0000": {"pencils": ["crimson", "unobtainium"]}})";
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --style colored-pencil --regions " +
                     path("map.png") + " --region-presets " + path("badpair.json"),
                 "no pencil named 'unobtainium'");
  std::ofstream(path("broken.gpl")) << "GIMP Palette\n12 34\n";
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --style colored-pencil --palette " + path("broken.gpl"),
                 "line 2: expected 'R G B name'");
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --style colored-pencil --palette nope",
                 "unknown palette 'nope'");
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --style colored-pencil --boundaries fuzzy",
                 "--boundaries");
  const auto palettes = run("palettes");
  EXPECT_EQ(palettes.status, 0);
  EXPECT_NE(palettes.out.find("artist-24 (24 pencils)"), std::string::npos);
}

TEST_F(Cli, AppliesAPresetPerRegionOfALabelMap) {
  cv::Mat map(48, 64, CV_8UC3, cv::Scalar(0, 0, 255));
  map(cv::Rect(32, 0, 32, 48)).setTo(cv::Scalar(255, 0, 0));
  cv::imwrite(path("map.png"), map);
  std::ofstream(path("map.json")) << R"({"#ff0000": "sky", "#0000ff": {"preset": "water", "l": 20}})";
  const auto result = run("render " + path("photo.png") + " -o " + path("out.png") + " --regions " + path("map.png") +
                          " --region-presets " + path("map.json"));
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(fs::exists(path("out.png")));
  std::ofstream(path("bad.json")) << R"({"#ff0000": "no-such-preset"})";
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --regions " + path("map.png") +
                     " --region-presets " + path("bad.json"),
                 "region presets '" + path("bad.json") + "': region #ff0000: unknown preset 'no-such-preset'");
  // What the style does not read is refused, not ignored: pencils for pastel, strokes for colored pencil.
  std::ofstream(path("pencils.json")) << R"({"#ff0000": {"pencils": ["crimson", "lemon yellow"]}})";
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --regions " + path("map.png") +
                     " --region-presets " + path("pencils.json"),
                 "region #ff0000 names \"pencils\", which only colored-pencil reads");
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --style colored-pencil --regions " +
                     path("map.png") + " --region-presets " + path("map.json"),
                 "sets stroke parameters (a preset, l, w, S, T, tau, density), which colored-pencil does not read");
  // Every value is checked as parsed, with the JSON path that holds it.
  const std::vector<std::pair<std::string, std::string>> bad_json = {
      {R"({"#ff0000": {"S": 4294967296}})", "\"S\" must be an integer in [0, 200]"},
      {R"({"#ff0000": {"S": 2.5}})", "\"S\" must be an integer"},
      {R"({"#ff0000": {"l": true}})", "\"l\" must be a number"},
      {R"({"#ff0000": {"density": -1}})", "\"density\" must be a number in [0.01, 8]"},
      {R"({"#12345g": "sky"})", "not of the form #rrggbb"},
      {R"({"#-12345": "sky"})", "not of the form #rrggbb"},
      {R"({"#FF0000": "sky", "#ff0000": "water"})", "named twice"},
      {R"({"#ff0000": {"preset": "sky", "zzz": 1}})", "unknown key \"zzz\""},
      {R"({"default": {"pencils": ["crimson", "lemon yellow"]}})", "cannot name pencils"},
  };
  for (const auto& [json, reason] : bad_json) {
    std::ofstream(path("strict.json")) << json;
    expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --regions " + path("map.png") +
                       " --region-presets " + path("strict.json"),
                   reason);
  }
  cv::imwrite(path("small-map.png"), cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 255)));
  expect_refused("render " + path("photo.png") + " -o " + path("x.png") + " --regions " + path("small-map.png") +
                     " --region-presets " + path("map.json"),
                 "small-map.png' is 10x10 but the image is 64x48");
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// No file a run writes may be one it reads or another of its outputs, however it is named; a run that
// cannot write all its outputs writes none of them.
TEST_F(Cli, NeverWritesOverAnInputOrAnotherOutput) {
  const std::string photo = path("photo.png");
  const std::string original = file_bytes(photo);
  cv::imwrite(path("map.png"), cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 255)));
  std::ofstream(path("map.json")) << R"({"#ff0000": "sky"})";
  std::ofstream(path("set.gpl")) << "GIMP Palette\nName: set\n255 0 0 red\n0 0 255 blue\n";
  fs::create_symlink(photo, path("link.png"));
  fs::create_hard_link(photo, path("hard.png"));
  const std::string regions = " --regions " + path("map.png") + " --region-presets " + path("map.json");
  const std::string out = " -o " + path("out.png");

  expect_refused("render " + photo + out + " --profile " + photo, "is the input");
  expect_refused("render " + photo + out + " --profile " + dir_.string() + "/./photo.png", "is the input");
  expect_refused("render " + photo + " -o " + path("link.png"), "is the input");
  expect_refused("render " + photo + out + " --profile " + path("hard.png"), "is the input");
  expect_refused("render " + photo + " -o " + path("map.png") + regions, "is the input");
  expect_refused("render " + photo + out + " --profile " + path("map.json") + regions, "is the input");
  expect_refused("render " + photo + out + " --style colored-pencil --palette " + path("set.gpl") + " --profile " +
                     path("set.gpl"),
                 "is the input");
  expect_refused("render " + photo + out + " --profile " + path("out.png"), "is also the output");
  expect_refused("render " + photo + out + " --profile " + dir_.string() + "/../" + dir_.filename().string() + "/out.png",
                 "is also the output");

  // A dump folder holding the input, or this run's picture, under a stage's name.
  fs::create_directories(path("dump"));
  fs::copy_file(photo, path("dump/picture.png"));
  expect_refused("render " + path("dump/picture.png") + out + " --dump-stages " + path("dump"), "is the input");
  EXPECT_EQ(file_bytes(path("dump/picture.png")), original);
  EXPECT_EQ(std::distance(fs::directory_iterator(path("dump")), fs::directory_iterator()), 1);
  expect_refused("render " + photo + " -o " + path("dump-new/paper.png") + " --dump-stages " + path("dump-new"),
                 "does not exist");
  // Any other output in the dump folder, before the render: the stages name its files.
  fs::create_directories(path("dump2"));
  expect_refused("render " + photo + " -o " + path("dump2/paper.png") + " --dump-stages " + path("dump2"),
                 "is inside the --dump-stages folder");
  expect_refused("render " + photo + out + " --profile " + path("dump2/p.json") + " --dump-stages " + path("dump2"),
                 "is inside the --dump-stages folder");
  EXPECT_TRUE(fs::is_empty(path("dump2")));
  std::ofstream(path("notes.txt")) << "a file";
  expect_refused("render " + photo + out + " --dump-stages " + path("notes.txt"), "is a file, not a folder");
  expect_refused("render " + photo + out + " --dump-stages " + path("out.png"), "is also the output");

  // A folder that takes no file (/proc) is found before the render, for a file and for a dump folder.
  expect_refused("render " + photo + out + " --dump-stages " + path("dump3") + " --profile /proc/pastel-profile.json",
                 "cannot write --profile '/proc/pastel-profile.json': '/proc' takes no new file");
  expect_refused("render " + photo + out + " --dump-stages /proc/pastel-dump/stages", "'/proc' takes no new file");

  EXPECT_EQ(file_bytes(photo), original);
  EXPECT_TRUE(fs::is_symlink(path("link.png")));
}

// Special files are never replaced or read, and a symlink named as an output is written through.
TEST_F(Cli, WritesThroughLinksAndNeverReplacesOrReadsSpecialFiles) {
  const std::string photo = path("photo.png");
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);
  expect_refused("render " + photo + " -o " + path("out.png") + " --profile " + path("fifo"), "not a regular file");
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
  expect_refused("render " + photo + " -o " + path("out.png") + " --profile /dev/null", "not a regular file");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  ASSERT_EQ(::mkfifo(path("fifo.gpl").c_str(), 0644), 0);
  expect_refused("render " + path("fifo") + " -o " + path("x.png"), "not a regular file");
  expect_refused("render " + photo + " -o " + path("x.png") + " --style colored-pencil --palette " + path("fifo.gpl"),
                 "not a regular file");
  fs::create_directories(path("real"));
  fs::create_symlink(path("real/target.png"), path("link.png"));
  const auto through = run("render " + photo + " -o " + path("link.png"));
  ASSERT_EQ(through.status, 0) << through.err;
  EXPECT_TRUE(fs::is_symlink(path("link.png")));
  EXPECT_EQ(cv::imread(path("real/target.png")).cols, 64);
  // Two names for one file, one of them a dangling link, are still one output.
  fs::create_symlink(path("m.json"), path("dangling.json"));
  expect_refused("render " + photo + " -o " + path("y.png") + " --save-regions " + path("m.png") + " --profile " +
                     path("dangling.json"),
                 "is also the");
}

// The tool removes only what it made: a `pocl` folder of the user's under the cache folder stays as it is
// (a private one is used beside it and removed after). A FIFO where a program binary or PoCL's manifest
// should be never blocks a run.
TEST_F(Cli, LeavesFoldersItDidNotMakeAndNeverBlocksOnItsCache) {
  const std::string mine = path("mine");
  fs::create_directories(mine + "/pocl/lib");
  std::ofstream(mine + "/pocl/README") << "my notes";
  std::ofstream(mine + "/pocl/lib/main.c") << "int main() {}";
  const std::string render = "render " + path("photo.png") + " --style pencil -o ";
  const auto kept = run(render + path("a.png"), "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + mine);
  ASSERT_EQ(kept.status, 0) << kept.err;
  EXPECT_EQ(file_bytes(mine + "/pocl/README"), "my notes");
  EXPECT_EQ(file_bytes(mine + "/pocl/lib/main.c"), "int main() {}");
  for (const auto& entry : fs::directory_iterator(mine)) {
    EXPECT_EQ(entry.path().filename().string().rfind("pocl-run-", 0), std::string::npos) << entry.path();
  }

  const std::string cache = path("cache");
  const std::string environment = "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + cache;
  ASSERT_EQ(run(render + path("b.png"), environment).status, 0);
  std::size_t fifos = 0;
  for (const auto& entry : fs::directory_iterator(cache)) {
    if (entry.path().extension() != ".bin" || fifos > 0) continue;
    fs::remove(entry.path());
    ASSERT_EQ(::mkfifo(entry.path().c_str(), 0644), 0);
    ++fifos;
  }
  ASSERT_EQ(fifos, 1u);
  fs::remove(cache + "/pocl/pastel-manifest");
  ASSERT_EQ(::mkfifo((cache + "/pocl/pastel-manifest").c_str(), 0644), 0);
  const auto again = run(render + path("c.png"), environment);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(file_bytes(path("c.png")), file_bytes(path("b.png")));
}

// PoCL's cache stays warm across runs: the empty temporary file PoCL leaves on every start is not damage (it
// had the next run empty the folder), a folder that lost the tool's marker but holds only PoCL's files is
// still the tool's (it had sent every run to a cold folder of its own), and folders of runs that were killed
// go once a run finds itself alone. Warm means PoCL's shared objects are the same files, not rebuilt.
TEST_F(Cli, KeepsPoclsCacheWarmAcrossRuns) {
  const std::string cache = path("cache");
  const std::string environment = "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + cache;
  const std::string render = "render " + path("photo.png") + " --style pencil -o ";
  ASSERT_EQ(run(render + path("a.png"), environment).status, 0);
  const auto shared_objects = [&] {
    std::map<std::string, fs::file_time_type> found;
    for (const auto& entry : fs::recursive_directory_iterator(cache + "/pocl")) {
      if (entry.path().extension() == ".so") found[entry.path().string()] = entry.last_write_time();
    }
    return found;
  };
  const auto first = shared_objects();
  ASSERT_FALSE(first.empty());
  std::ofstream(cache + "/pocl/tempfile_AbC123");
  ASSERT_EQ(run(render + path("b.png"), environment).status, 0);
  EXPECT_EQ(shared_objects(), first) << "a leftover temporary file emptied the cache";

  // The marker and the manifest gone (a removal cut short), an abandoned run's folder beside.
  fs::remove(cache + "/pocl/pastel-owned");
  fs::remove(cache + "/pocl/pastel-manifest");
  fs::create_directories(cache + "/pocl-run-Zz9Yy8/AA");
  std::ofstream(cache + "/pocl-run-Zz9Yy8/pastel-owned") << "x";
  ASSERT_EQ(run(render + path("c.png"), environment).status, 0);
  EXPECT_TRUE(fs::exists(cache + "/pocl/pastel-owned"));
  EXPECT_FALSE(fs::exists(cache + "/pocl-run-Zz9Yy8"));
  const auto rebuilt = shared_objects();
  ASSERT_EQ(run(render + path("d.png"), environment).status, 0);
  EXPECT_EQ(shared_objects(), rebuilt) << "the run after the recovery is warm";
  for (const auto& entry : fs::directory_iterator(cache)) {
    EXPECT_EQ(entry.path().filename().string().rfind("pocl-run-", 0), std::string::npos) << entry.path();
  }
  EXPECT_EQ(file_bytes(path("d.png")), file_bytes(path("a.png")));
}

// PoCL keeps one shared object per (kernel, work-group size) it compiled. The tool asks it for the generic
// work-group function only, so a cold render compiles each kernel once, and a second size compiles nothing.
TEST_F(Cli, CompilesEachKernelOnceWhateverItsWorkGroupSize) {
  const std::string cache = path("cache");
  const std::string environment = "-u POCL_CACHE_DIR -u POCL_WORK_GROUP_SPECIALIZATION PASTEL_CACHE_DIR=" + cache;
  const auto objects_per_kernel = [&] {
    std::map<std::string, int> found;
    for (const auto& entry : fs::recursive_directory_iterator(cache + "/pocl")) {
      if (entry.path().extension() == ".so") ++found[entry.path().parent_path().parent_path().string()];
    }
    return found;
  };
  ASSERT_EQ(run("render " + path("photo.png") + " -o " + path("a.png"), environment).status, 0);
  const auto compiled = objects_per_kernel();
  ASSERT_GT(compiled.size(), 10u);
  for (const auto& [kernel, objects] : compiled) EXPECT_EQ(objects, 1) << kernel;
  cv::Mat other(137, 211, CV_8UC3, cv::Scalar(40, 160, 220));
  other(cv::Rect(60, 20, 80, 80)).setTo(cv::Scalar(200, 30, 90));
  ASSERT_TRUE(cv::imwrite(path("other.png"), other));
  ASSERT_EQ(run("render " + path("other.png") + " -o " + path("b.png"), environment).status, 0);
  EXPECT_EQ(objects_per_kernel(), compiled) << "a second size compiled kernels again";
}

// `pastel warm-up` leaves every style compiled: a render after it, of a photo and size it never saw, builds
// no program and makes PoCL compile nothing. A device it cannot find is one line and exit 1.
TEST_F(Cli, WarmUpCompilesWhatARenderRuns) {
  const std::string cache = path("cache");
  const std::string environment = "-u POCL_CACHE_DIR PASTEL_CACHE_DIR=" + cache;
  const auto warm = run("warm-up", environment);
  ASSERT_EQ(warm.status, 0) << warm.err;
  EXPECT_NE(warm.err.find("warm-up: colored-pencil on"), std::string::npos) << warm.err;
  const auto files = [&] {
    std::set<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(cache)) {
      const auto name = entry.path().filename().string();
      if (entry.is_regular_file() && name != "last_accessed" && name.rfind("tempfile_", 0) != 0 &&
          name.rfind("pastel-", 0) != 0) {
        found.insert(entry.path().string());
      }
    }
    return found;
  };
  const auto compiled = files();
  for (const char* style : {"pastel", "pencil", "colored-pencil"}) {
    const auto result = run("render " + path("photo.png") + " -o " + path("w.png") + " --style " + style, environment);
    ASSERT_EQ(result.status, 0) << result.err;
    EXPECT_EQ(files(), compiled) << style << ": the render compiled what the warm-up had not";
  }
  expect_refused("warm-up --device 7", "--device '7': device index 7 is out of range");
}

// A commit that fails while moving its outputs into place gives back every file it had replaced.
TEST_F(Cli, AFailedCommitRestoresWhatItReplaced) {
  std::ofstream(path("out.png")) << "the old picture";
  std::ofstream(path("p.json")) << "the old profile";
  fs::create_directories(path("dump"));
  std::ofstream(path("dump/picture.png")) << "an old dump";
  // An immutable file cannot be replaced, so the commit fails on it after the picture and the profile moved.
  if (std::system(("chattr +i " + path("dump/picture.png") + " 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "this file system has no immutable attribute (chattr)";
  }
  const auto result = run("render " + path("photo.png") + " -o " + path("out.png") + " --profile " + path("p.json") +
                          " --dump-stages " + path("dump"));
  std::system(("chattr -i " + path("dump/picture.png")).c_str());
  EXPECT_NE(result.status, 0);
  EXPECT_NE(result.err.find("could not move"), std::string::npos) << result.err;
  EXPECT_EQ(file_bytes(path("out.png")), "the old picture");
  EXPECT_EQ(file_bytes(path("p.json")), "the old profile");
  EXPECT_EQ(file_bytes(path("dump/picture.png")), "an old dump");
  for (const auto& folder : {dir_, fs::path(path("dump"))}) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      EXPECT_EQ(entry.path().filename().string().rfind(".pastel-", 0), std::string::npos) << entry.path();
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(path("dump")), fs::directory_iterator()), 1);
}

// A photo with a subject: a textured square and a smooth disc on a gradient.
void write_subject(const std::string& path) {
  cv::Mat photo(120, 160, CV_8UC3);
  cv::RNG rng(7);
  for (int y = 0; y < photo.rows; ++y)
    for (int x = 0; x < photo.cols; ++x) {
      cv::Vec3b color(static_cast<uchar>(150 + x / 4), static_cast<uchar>(170 + y / 8), 200);
      if (std::abs(x - 50) < 22 && std::abs(y - 60) < 22) color = rng.uniform(0, 2) ? cv::Vec3b(30, 60, 120) : cv::Vec3b(90, 160, 230);
      if (std::hypot(x - 120, y - 50) < 18) color = cv::Vec3b(40, 40, 200);
      photo.at<cv::Vec3b>(y, x) = color;
    }
  cv::imwrite(path, photo);
}

TEST_F(Cli, SavedAutomaticRegionsRenderTheSamePictureAndCanBeEdited) {
  write_subject(path("subject.png"));
  const std::string photo = path("subject.png");
  const auto saved = run("render " + photo + " -o " + path("auto.png") + " --save-regions " + path("map.png"));
  ASSERT_EQ(saved.status, 0) << saved.err;
  std::ifstream json_file(path("map.json"));
  const auto presets = nlohmann::json::parse(json_file);
  ASSERT_TRUE(presets.contains("default"));
  EXPECT_GE(presets.size(), 3u) << "several regions on a photo with a subject";
  for (const auto& [key, entry] : presets.items()) {
    for (const char* field : {"l", "w", "S", "T", "tau", "density"}) EXPECT_TRUE(entry.contains(field)) << key << " " << field;
  }
  const std::string reuse = " --regions " + path("map.png") + " --region-presets " + path("map.json");
  const auto again = run("render " + photo + " -o " + path("again.png") + reuse);
  ASSERT_EQ(again.status, 0) << again.err;
  const cv::Mat a = cv::imread(path("auto.png")), b = cv::imread(path("again.png"));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "the saved map reproduces the automatic picture bit for bit";

  // One region repainted with another preset changes the picture there.
  auto edited = presets;
  for (auto& [key, entry] : edited.items()) {
    if (key != "default") entry = "all-smearing";
  }
  std::ofstream(path("edited.json")) << edited.dump();
  const auto changed = run("render " + photo + " -o " + path("edited.png") + " --regions " + path("map.png") +
                           " --region-presets " + path("edited.json"));
  ASSERT_EQ(changed.status, 0) << changed.err;
  EXPECT_GT(cv::norm(a, cv::imread(path("edited.png")), cv::NORM_INF), 0.0);

  const std::string out = " -o " + path("x.png");
  expect_refused("render " + photo + out + " --save-regions " + path("no/such/map.png"), "does not exist");
  expect_refused("render " + photo + out + " --save-regions " + photo, "is the input");
  expect_refused("render " + photo + out + " --save-regions " + path("x.png"), "is also the output");
  expect_refused("render " + photo + out + " --save-regions " + path("m.png") + " --profile " + path("m.json"),
                 "is also the --profile");
  expect_refused("render " + photo + out + " --save-regions " + path("m.jpg"), "must be a .png");
  expect_refused("render " + photo + out + " --save-regions " + path("m.png") + " --preset building", "needs --preset auto");
  expect_refused("render " + photo + out + " --save-regions " + path("map.png") + reuse, "is the input");
  expect_refused("render " + photo + out + " --save-regions " + path("m.png") + reuse, "needs --preset auto");
  for (const char* scale : {"0", "-1", "25", "nan", "inf", "''"}) {
    expect_refused("render " + photo + out + " --stroke-scale " + scale, "--stroke-scale");
  }
  expect_refused("render " + photo + out + " --grain nan", "--grain must be in [0, 2]");
  expect_refused("render " + photo + out + " --filter-band-mib nan", "--filter-band-mib must be in [1, 65536]");
  for (const char* value : {"-0.1", "1.5", "nan", "''"}) {
    expect_refused("render " + photo + out + " --detail " + value, "--detail");
    expect_refused("render " + photo + out + " --lines " + value, "--lines");
  }
}

// A batch writes each good photo as one render of it would, reports the bad ones and exits non-zero.
TEST_F(Cli, RendersABatchIntoAFolderAndReportsTheBadPhotos) {
  fs::create_directories(path("photos"));
  fs::create_directories(path("out"));
  write_subject(path("photos/subject.png"));
  cv::Mat other(40, 56, CV_8UC3);
  cv::randu(other, 0, 255);
  cv::imwrite(path("photos/noise.jpg"), other);
  std::ofstream(path("photos/broken.png")) << "not an image";
  std::ofstream(path("photos/notes.txt")) << "not a photo either: no image extension, so a folder skips it";
  fs::create_symlink("self.png", path("photos/self.png"));  // a link loop is skipped, as a FIFO would be
  const auto batch = run("render " + path("photos") + " " + path("photo.png") + " " + path("missing.png") +
                         " --style pencil --output-dir " + path("out"));
  EXPECT_EQ(batch.status, 1) << batch.err;
  EXPECT_NE(batch.err.find("3 of 5 photos written"), std::string::npos) << batch.err;
  EXPECT_NE(batch.err.find("failed: " + path("photos/broken.png") + ": input"), std::string::npos) << batch.err;
  EXPECT_NE(batch.err.find("failed: " + path("missing.png") + ": input"), std::string::npos) << batch.err;
  for (const char* name : {"subject", "noise", "photo"}) {
    const std::string source = std::string(name) == "photo" ? path("photo.png")
                               : std::string(name) == "noise" ? path("photos/noise.jpg") : path("photos/subject.png");
    const auto single = run("render " + source + " --style pencil -o " + path(std::string("single-") + name + ".png"));
    ASSERT_EQ(single.status, 0) << single.err;
    EXPECT_EQ(file_bytes(path(std::string("out/") + name + ".png")), file_bytes(path(std::string("single-") + name + ".png")))
        << name;
  }
  EXPECT_FALSE(fs::exists(path("out/broken.png")));
  EXPECT_FALSE(fs::exists(path("out/notes.png")));
  // Refused before any photo is read: the folder, the names, options for one photo, options out of range.
  const std::string photo = path("photo.png");
  expect_refused("render " + photo + " " + path("photos/subject.png"), "several photos need --output-dir DIR");
  expect_refused("render " + photo + " --output-dir " + path("nowhere"), "--output-dir '" + path("nowhere") + "' does not exist");
  expect_refused("render " + photo + " --output-dir " + photo, "is not a folder");
  expect_refused("render " + photo + " --output-dir " + path("out") + " -o " + path("x.png"), "-o names one picture");
  expect_refused("render " + photo + " --output-dir " + path("out") + " --profile " + path("p.json"),
                 "--profile is for one photo, not a batch");
  fs::create_directories(path("again"));
  write_subject(path("again/photo.png"));
  expect_refused("render " + photo + " " + path("again/photo.png") + " --output-dir " + path("out"), "would both be written to");
  expect_refused("render " + photo + " " + path("photos") + " --output-dir " + path("out") + " --layers 99", "--layers");
}

// Over two devices a batch renders each photo whole on one of them, two at a time: the same files as on one
// device, the bad photo reported and the others written.
TEST_F(Cli, RendersABatchOnTwoDevicesAsOnOne) {
  fs::create_directories(path("photos"));
  write_subject(path("photos/subject.png"));
  for (int i = 0; i < 3; ++i) {
    cv::Mat other(40 + 8 * i, 56, CV_8UC3);
    cv::randu(other, 0, 255);
    cv::imwrite(path("photos/noise" + std::to_string(i) + ".png"), other);
  }
  std::ofstream(path("photos/broken.png")) << "not an image";
  for (const char* style : {"pastel", "colored-pencil"}) {
    for (const char* devices : {"0", "0,1"}) {
      const std::string out = path(std::string("out-") + style + "-" + devices);
      fs::create_directories(out);
      const auto batch = run("render " + path("photos") + " --style " + style + " --device " + devices + " --output-dir " + out,
                             kTwoDevices);
      EXPECT_EQ(batch.status, 1) << batch.err;
      EXPECT_NE(batch.err.find("4 of 5 photos written"), std::string::npos) << batch.err;
      EXPECT_NE(batch.err.find("failed: " + path("photos/broken.png") + ": input"), std::string::npos) << batch.err;
    }
    for (const char* name : {"subject", "noise0", "noise1", "noise2"}) {
      const auto on = [&](const char* devices) {
        return file_bytes(path(std::string("out-") + style + "-" + devices + "/" + name + ".png"));
      };
      EXPECT_FALSE(on("0").empty()) << style << " " << name;
      EXPECT_EQ(on("0"), on("0,1")) << style << " " << name;
    }
  }
  fs::create_directories(path("out"));
  expect_refused("render " + path("photos") + " --device 0,1 --output-dir " + path("out") + " --place etf=1",
                 "--place is for one photo, not a batch", kTwoDevices);
}

TEST_F(Cli, ListsPresetsAndDevices) {
  const auto presets = run("presets");
  ASSERT_EQ(presets.status, 0);
  for (const char* name : {"building", "botanical", "water", "leaves", "sky", "trunk", "grass", "skin", "hair", "cloth",
                           "background", "all-smearing", "label", "others", "beach-fg", "beach-bg", "charcoal",
                           "pencil", "pencil-classic", "pencil-long", "pencil-dark", "pencil-drawn"}) {
    EXPECT_NE(presets.out.find(name), std::string::npos) << name;
  }
  const auto devices = run("devices");
  ASSERT_EQ(devices.status, 0) << devices.err;
  EXPECT_NE(devices.out.find("0: "), std::string::npos);
}

TEST_F(Cli, PrintsItsVersionAndAHelpThatTeaches) {
  const auto version = run("--version", "PASTEL_CACHE_DIR=" + path("kernel-cache"));
  ASSERT_EQ(version.status, 0) << version.err;
  EXPECT_EQ(version.out.rfind("pastel 0.2.0\nOpenCL devices:\n  0: ", 0), 0u) << version.out;
  EXPECT_NE(version.out.find("kernel cache: " + path("kernel-cache")), std::string::npos) << version.out;
  const auto help = run("render --help");
  ASSERT_EQ(help.status, 0) << help.err;
  std::size_t at = 0;
  // The groups in this order, each holding one of its flags.
  for (const char* part : {"Common:", "--style", "Pastel and charcoal:", "--detail", "Thick filter (pastel, charcoal):",
                           "--tau", "Pencil:", "--lambda1", "Colored pencil:", "--palette", "Segmentation:", "--seg-k",
                           "Input and output:", "--output-dir", "Devices:", "--place", "Examples:"}) {
    at = help.out.find(part, at);
    ASSERT_NE(at, std::string::npos) << part << " missing or out of order in\n" << help.out;
  }
  EXPECT_EQ(std::count(help.out.begin() + static_cast<std::ptrdiff_t>(at), help.out.end(), '\n'), 7)
      << "three examples";
}

TEST_F(Cli, RefusesBadInputsCleanly) {
  const std::string photo = path("photo.png");
  const std::string out = " -o " + path("out.png");
  std::ofstream(path("notes.txt")) << "not an image";
  std::ofstream(path("empty.png")).close();
  expect_refused("render " + path("missing.png") + out, "does not exist");
  expect_refused("render " + path("notes.txt") + out, "not an image");
  expect_refused("render " + path("empty.png") + out, "not an image");
  // A truncated PNG: libpng's own complaint stays off the terminal, our line is the only one.
  const std::string whole = file_bytes(path("photo.png"));
  std::ofstream(path("truncated.png"), std::ios::binary) << whole.substr(0, whole.size() / 2);
  expect_refused("render " + path("truncated.png") + out, "not an image");
  expect_refused("render " + dir_.string() + out, "is a folder");
  expect_refused("render " + photo + out + " --device-memory-limit 0.05", "would need about");
  expect_refused("render " + photo + out + " --preset nope", "unknown preset 'nope'");
  expect_refused("render " + photo + out + " --device no-such-device", "no OpenCL device matches");
  expect_refused("render " + photo + out + " --device 99", "out of range");
  expect_refused("render " + photo + out + " --style watercolour", "unknown style 'watercolour' (known: pastel, pencil");
  expect_refused("render " + photo + out + " --style pencil --lambda1 2", "--lambda1");
  expect_refused("render " + photo + out + " --style pencil --preset building", "unknown pencil preset");
  expect_refused("render " + photo + out + " --style pencil --lic-length -3", "--lic-length");
  expect_refused("render " + photo + out + " --style pencil --outline-source edges", "--outline-source must be");
  expect_refused("render " + photo + out + " --style pencil --tone 1.5", "--tone must be in [0, 1]");
  // An empty value is no value, for every option that takes one.
  for (const char* option : {"--grain", "--hue-prior", "--style", "--seg-k", "--tau", "--along", "--palette", "--lines", "--tone"})
    expect_refused("render " + photo + out + " " + option + " ''", std::string(option) + ": empty value");
  expect_refused("render " + photo + out + " --style colored-pencil --transparency 0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9",
                 "--transparency takes at most 8 values");
  // An option the chosen style does not read is refused rather than ignored.
  expect_refused("render " + photo + out + " --style pencil --hue-prior 1", "--hue-prior applies to colored-pencil, not pencil");
  expect_refused("render " + photo + out + " --style pencil -S 20", "--along applies to pastel, charcoal, not pencil");
  expect_refused("render " + photo + out + " --stroke-scale 2 --style colored-pencil", "--stroke-scale applies to");
  expect_refused("render " + photo + out + " --tone 0.5", "--tone applies to pencil, pencil-classic, not pastel");
  // Charcoal sets its own layer, compositing, colour rule and grain; pencil-classic's noise follows the tone.
  for (const char* option : {"--layers 3", "--composite alpha", "--saturated-on bottom", "--darker", "--grain 0.5"})
    expect_refused("render " + photo + out + " --style charcoal " + option, "applies to");
  for (const char* option : {"--lambda1 0.3", "--lambda2 0.3", "--noise-min 10", "--noise-max 200"})
    expect_refused("render " + photo + out + " --style pencil-classic " + option, "applies to pencil, not pencil-classic");
  expect_refused("render " + photo + out + " --style pencil --regions a.png --region-presets a.json",
                 "--regions applies to pastel, charcoal, colored-pencil, not pencil");
  expect_refused("render " + photo + out + " --filter exact --filter-bins 8", "--filter-bins applies to the fast thick filter");
  expect_refused("render " + photo + out + " --sharp-boundaries --filter-orientations 16",
                 "--filter-orientations applies to the fast thick filter, not --sharp-boundaries");
  // Each in range, together blank paper or a contradiction.
  for (const char* blank : {"--noise-min 255 --noise-max 255 --outline 0 --tone 0", "--lambda1 0 --lambda2 0 --outline 0 --tone 0",
                            "--lic-length 0 --outline 0 --tone 0 --noise-min 255"})
    expect_refused("render " + photo + out + " --style pencil " + blank, "these pencil settings draw nothing but paper");
  expect_refused("render " + photo + out + " --style pencil --noise-max 100 --noise-min 200",
                 "--noise-min 200 is above --noise-max 100");
  std::ofstream(path("white.gpl")) << "GIMP Palette\n250 245 230 cream\n246 240 224 ivory\n";
  expect_refused("render " + photo + out + " --style colored-pencil --palette " + path("white.gpl"),
                 "every pencil is within 13 of 255 of the paper's colour");
  expect_refused("render " + photo + out + " --stroke-scale 1e-300", "--stroke-scale must be in [0.05, 20]");
  expect_refused("render " + photo + out + " --style pencil --style charcoal", "--style is given more than once");
  expect_refused("render " + photo + out + " --sharp-boundaries --filter fast", "cannot go with --filter fast");
  expect_refused("render " + photo + out + " --style pencil --noise-min -2", "--noise-min must be in [0, 255], or -1");
  // A palette or region JSON far larger than any real one is refused before it is read.
  std::ofstream(path("big.gpl")) << "GIMP Palette\n" << std::string(2 << 20, '#');
  expect_refused("render " + photo + out + " --style colored-pencil --palette " + path("big.gpl"), "KiB such a file may have");
  for (const char* value : {"-1", "nan", "inf", "4.5"})
    expect_refused("render " + photo + out + " --style colored-pencil --hue-prior " + value, "--hue-prior must be in [0, 4]");
  // In range but undrawable: blank paper from the fast filter, a half-hour exact filter.
  expect_refused("render " + photo + out + " --intensity-sigma 0.005", "cannot resolve --intensity-sigma 0.005");
  expect_refused("render " + std::string(PASTEL_EXAMPLES) + "/coffee.png" + out + " --filter exact -S 200 -T 50 --tau 90",
                 "min on a 2-core CPU");
  // Every pixel of a noise image its own region, each scored against 64 x 64 pencils at 8 transparencies, with
  // no hue prior to rule pairs out.
  cv::Mat noise(100, 100, CV_8UC3);
  cv::randu(noise, 0, 255);
  ASSERT_TRUE(cv::imwrite(path("noise.png"), noise));
  std::ofstream many(path("many.gpl"));
  many << "GIMP Palette\n";
  for (int c = 0; c < 64; ++c) many << (c * 37) % 256 << " " << (c * 91) % 256 << " " << (c * 53) % 256 << " p" << c << "\n";
  many.close();
  expect_refused("render " + path("noise.png") + out +
                     " --style colored-pencil --seg-k 0.0001 --seg-min-size 1 --palette " + path("many.gpl") +
                     " --transparency 0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8 --hue-prior 0",
                 " s on a 2-core CPU); it takes at most");
  expect_refused("render " + photo + out + " -l 0", "stroke length");
  expect_refused("render " + photo + out + " --tau 400", "angular spread");
  expect_refused("render " + photo + out + " --layers 99", "--layers");
  expect_refused("render " + photo + out + " --seg-k -5", "--seg-k");
  expect_refused("render " + photo + out + " --composite screen", "--composite");
  // CLI11's refusals in the tool's words: what the flag takes, what it got.
  expect_refused("render " + photo + out + " -S lots", "--along takes a whole number, not 'lots'");
  expect_refused("render " + photo + out + " -S 2.5", "--along takes a whole number, not '2.5'");
  expect_refused("render " + photo + out + " --seed -1", "--seed takes a whole number from 0 to 4294967295, not '-1'");
  expect_refused("render " + photo + out + " --grain abc", "--grain takes a number, not 'abc'");
  expect_refused("render " + photo + out + " --filter-band-mib 0.5", "--filter-band-mib must be in [1, 65536] MiB");
  expect_refused("render " + photo + out + " --nope", "unexpected argument '--nope'");
  expect_refused("", "say what to do: pastel render PHOTO -o OUT");
  expect_refused("render", "no input photo given");
  expect_refused("render " + photo + " -o", "--output needs a value");
  expect_refused("render " + photo + out + " --density 1e9", "coverage --density must be in [0.01, 8], got 1e+09");
  expect_refused("render " + photo + " -o " + photo, "is the input");
  expect_refused("render " + photo + " -o " + path("no/such/folder/out.png"), "does not exist");
  expect_refused("render " + photo + " -o " + path("out.xyz"), "not an image type this tool writes");
  // Types that would fail only after the render: no extension (".png" is a hidden file's name), OpenEXR.
  expect_refused("render " + photo + " -o " + path(".png"), "not an image type this tool writes");
  expect_refused("render " + photo + " -o " + path("out.exr"), "not an image type this tool writes");
  // A newline in a name stays one line; a memory limit that is no number is refused.
  expect_refused("render '" + path("two\nlines.png") + "' -o " + path("out.png"), "two\\nlines.png' does not exist");
  // A byte that is not UTF-8 is escaped too; UTF-8 itself is shown as it is.
  expect_refused("render '" + path("latin\xe9.png") + "' -o " + path("out.png"), "latin\\xe9.png' does not exist");
  expect_refused("render '" + path("caf\xc3\xa9.png") + "' -o " + path("out.png"), "caf\xc3\xa9.png' does not exist");
  expect_refused("render --bogus", "unexpected argument '--bogus'");
  expect_refused("render " + photo + " -o " + path("out.png") + " --device-memory-limit nan", "--device-memory-limit must be in");
  // A float image with a NaN sample (a portable float map: OpenCV's float TIFF writer loses the NaN).
  cv::Mat nan_image(8, 8, CV_32FC3, cv::Scalar::all(0.5));
  nan_image.at<cv::Vec3f>(3, 4)[1] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(cv::imwrite(path("nan.pfm"), nan_image));
  expect_refused("render " + path("nan.pfm") + " -o " + path("out.png"), "has NaN or infinite samples");
  expect_refused("render " + photo, "no output path given");
}

}  // namespace
