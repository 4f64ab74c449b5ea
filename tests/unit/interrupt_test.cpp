// Interrupt and resume: SIGINT after a few iterations saves the image and a checkpoint and
// exits 0; resuming gives the same image, bit for bit, as an uninterrupted run. A second
// SIGINT exits at once and leaves the last written files intact.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "image/image_io.h"
#include "render/checkpoint.h"
#include "test_util.h"

extern char** environ;

namespace plc {
namespace {

using test::TempDir;

// Starts plc with args (split on spaces) in the background, output to dir/err.txt.
pid_t startPlc(const std::string& args, const TempDir& dir) {
  // Appended piece by piece: GCC 12's -Warray-bounds misreads the chain of operator+ here.
  std::string cmd = PLC_BINARY;
  cmd += " " + args;
  cmd += " 2>" + dir.file("err.txt");
  cmd += " >/dev/null";
  pid_t pid;
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  // exec so that the signal reaches plc itself, not only the shell
  std::string execCmd = "exec " + cmd;
  argv[2] = execCmd.c_str();
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits until the CSV log has at least `rows` data rows (or a timeout).
bool waitForRows(const std::string& log, int rows) {
  for (int i = 0; i < 600; ++i) {
    std::string text = test::readFile(log);
    if (std::count(text.begin(), text.end(), '\n') >= rows + 1) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Waits until pid is plc (the shell has exec'd it) and catches SIGINT: in /proc/PID/status
// (Linux), Name is plc and the SigCgt mask has bit 1 set.
bool waitForSigintHandler(pid_t pid) {
  const std::string status = "/proc/" + std::to_string(pid) + "/status";
  for (int i = 0; i < 3000; ++i) {
    std::string text = test::readFile(status);
    size_t at = text.find("SigCgt:");
    if (text.find("Name:\tplc\n") != std::string::npos && at != std::string::npos &&
        (std::stoull(text.substr(at + 7), nullptr, 16) & (1ull << (SIGINT - 1))))
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

const std::string kScene = test::sourcePath("scenes/furnace/furnace.json");
const std::string kArgs = kScene + " --integrator lightcuts --vpls 2000 --spp 1 --width 32 --height 32 --iterations 30 --seed 11 -q";

TEST(Interrupt, SigintThenResumeIsBitIdenticalToAnUninterruptedRun) {
  TempDir dir;
  ASSERT_EQ(test::runPlc("render " + kArgs + " -o " + dir.file("full.pfm")).exitCode, 0);
  pid_t pid = startPlc("render " + kArgs + " -o " + dir.file("part.pfm") + " --log " + dir.file("log.csv") +
                           " --checkpoint " + dir.file("part.ckpt"),
                       dir);
  ASSERT_TRUE(waitForRows(dir.file("log.csv"), 3));
  kill(pid, SIGINT);
  EXPECT_EQ(waitExit(pid), 0) << test::readFile(dir.file("err.txt"));
  std::string err = test::readFile(dir.file("err.txt"));
  EXPECT_NE(err.find("resume with: plc render --resume " + dir.file("part.ckpt")), std::string::npos) << err;
  Checkpoint ck = readCheckpoint(dir.file("part.ckpt"));
  EXPECT_GE(ck.passes, 3);
  EXPECT_LT(ck.passes, 30) << "the interrupt came too late to test anything";
  auto resumed = test::runPlc("render --resume " + dir.file("part.ckpt"));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  EXPECT_EQ(test::readFile(dir.file("full.pfm")), test::readFile(dir.file("part.pfm")));
  EXPECT_EQ(readCheckpoint(dir.file("part.ckpt")).passes, 30);
}

TEST(Interrupt, SecondSigintExitsAtOnceLeavingGoodFiles) {
  TempDir dir;
  // The good files: one short pass writes the image and the checkpoint.
  const std::string outputs = " -o " + dir.file("x.exr") + " --checkpoint " + dir.file("x.ckpt");
  ASSERT_EQ(test::runPlc("render " + kScene + " --integrator lightcuts --vpls 2000 --spp 1 --iterations 1 -q" + outputs)
                .exitCode,
            0);
  const std::string image = test::readFile(dir.file("x.exr")), checkpoint = test::readFile(dir.file("x.ckpt"));
  // A render to the same files whose first pass takes seconds on one thread (4096 samples per
  // pixel), so that both signals land inside it on any machine, with no timing assumed.
  pid_t pid = startPlc("render " + kScene + " --integrator lightcuts --vpls 2000 --spp 4096 --iterations 50 " +
                           "--threads 1 -q --write-every 1" + outputs,
                       dir);
  // The first signal once plc catches SIGINT (earlier, the default action would end it at once).
  ASSERT_TRUE(waitForSigintHandler(pid)) << test::readFile(dir.file("err.txt"));
  kill(pid, SIGINT);
  // Two signals sent at once may merge into one: send the second once plc says it has the first.
  for (int i = 0; i < 500 && test::readFile(dir.file("err.txt")).find("interrupted:") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGINT);
  EXPECT_EQ(waitExit(pid), 130) << test::readFile(dir.file("err.txt"));
  std::string err = test::readFile(dir.file("err.txt"));
  EXPECT_NE(err.find("interrupted again: exiting now"), std::string::npos) << err;
  // The last written files are whole and unchanged, and no temporaries are left.
  EXPECT_EQ(test::readFile(dir.file("x.exr")), image);
  EXPECT_EQ(test::readFile(dir.file("x.ckpt")), checkpoint);
  EXPECT_EQ(readImage(dir.file("x.exr")).width, 64);
  EXPECT_EQ(readCheckpoint(dir.file("x.ckpt")).passes, 1);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "x.exr" || name == "x.ckpt" || name == "err.txt") << "left behind: " << name;
  }
}

// A bundled scene's copy in dir without its render block (as a user's scene has none), and
// the arguments of a small lightcuts render of it.
std::string withoutRenderBlock(const TempDir& dir, const std::string& folder, const std::string& name,
                               std::initializer_list<const char*> files) {
  for (const char* f : files) std::filesystem::copy(test::sourcePath("scenes/" + folder + "/" + f), dir.file(f));
  nlohmann::json scene = nlohmann::json::parse(test::readFile(test::sourcePath("scenes/" + folder + "/" + name + ".json")));
  scene.erase("render");
  test::writeFile(dir.file(name + ".json"), scene.dump());
  return "render " + dir.file(name + ".json") + " --integrator lightcuts --vpls 2000 --width 24 --height 24 -q";
}

// Without --spp in the scene or on the command line, lightcuts chooses the mean count from
// iterations 0 and 1: a render resumed at iteration 3 renders both again and gets the same
// count, and the same compensation rays chosen with it, so the same image bit for bit. A
// checkpoint from before the choice (no auto-spp key) keeps the count it had.
TEST(Interrupt, AChosenSampleCountResumesBitIdentically) {
  TempDir dir;
  std::string args = withoutRenderBlock(dir, "cornell-box", "cornell-box", {"cornell_diffuse_area.obj", "cornell_diffuse_area.mtl"});
  auto full = test::runPlc(args + " --iterations 5 --stats -o " + dir.file("full.pfm"));
  ASSERT_EQ(full.exitCode, 0) << full.err;
  nlohmann::json stats = nlohmann::json::parse(full.out);
  EXPECT_GT(stats.at("spp_chosen").get<int>(), 0);  // chosen, and used from iteration 2 on
  EXPECT_GT(stats.at("compensation_samples_chosen").get<int>(), 0);  // and the compensation rays with it
  // Two iterations use no chosen count: none is reported.
  auto two = test::runPlc(args + " --iterations 2 --stats -o " + dir.file("two.pfm"));
  ASSERT_EQ(two.exitCode, 0) << two.err;
  EXPECT_EQ(nlohmann::json::parse(two.out).at("spp_chosen"), 0);
  ASSERT_EQ(test::runPlc(args + " --iterations 3 --checkpoint " + dir.file("a.ckpt") + " -o " + dir.file("part.pfm")).exitCode, 0);
  Checkpoint ck = readCheckpoint(dir.file("a.ckpt"));
  EXPECT_EQ(ck.options.at("image").at("auto-spp"), true);
  EXPECT_EQ(ck.options.at("image").at("auto-compensation-samples"), true);
  auto resumed = test::runPlc("render --resume " + dir.file("a.ckpt") + " --iterations 5 --stats -o " + dir.file("resumed.pfm"));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(resumed.out).at("spp_chosen"), stats.at("spp_chosen"));
  EXPECT_EQ(nlohmann::json::parse(resumed.out).at("compensation_samples_chosen"), stats.at("compensation_samples_chosen"));
  EXPECT_EQ(test::readFile(dir.file("full.pfm")), test::readFile(dir.file("resumed.pfm")));
  // --spp now would mix counts in one render: refused.
  auto spp = test::runPlc("render --resume " + dir.file("a.ckpt") + " --iterations 5 --spp 8 -o " + dir.file("x.pfm"));
  EXPECT_EQ(spp.exitCode, 2);
  EXPECT_NE(spp.err.find("--spp is incompatible with the checkpoint"), std::string::npos) << spp.err;
  auto comp = test::runPlc("render --resume " + dir.file("a.ckpt") + " --iterations 5 --compensation-samples 2 -o " +
                           dir.file("x.pfm"));
  EXPECT_EQ(comp.exitCode, 2);
  EXPECT_NE(comp.err.find("--compensation-samples is incompatible with the checkpoint"), std::string::npos) << comp.err;
  // Given --compensation-samples, only the count is chosen, and the checkpoint says so.
  auto given = test::runPlc(args + " --iterations 3 --compensation-samples 1 --stats --checkpoint " + dir.file("c.ckpt") +
                            " -o " + dir.file("c.pfm"));
  ASSERT_EQ(given.exitCode, 0) << given.err;
  EXPECT_EQ(nlohmann::json::parse(given.out).at("compensation_samples_chosen"), 0);
  EXPECT_GT(nlohmann::json::parse(given.out).at("spp_chosen").get<int>(), 0);
  EXPECT_EQ(readCheckpoint(dir.file("c.ckpt")).options.at("image").at("auto-compensation-samples"), false);
  ck.options["image"].erase("auto-spp");
  ck.options["image"].erase("auto-compensation-samples");
  writeCheckpoint(dir.file("old.ckpt"), ck);
  auto old = test::runPlc("render --resume " + dir.file("old.ckpt") + " --iterations 5 --stats -o " + dir.file("old.pfm"));
  ASSERT_EQ(old.exitCode, 0) << old.err;
  EXPECT_EQ(nlohmann::json::parse(old.out).at("spp_chosen"), 0);
  EXPECT_EQ(nlohmann::json::parse(old.out).at("compensation_samples_chosen"), 0);
  // Sunpatch's near field (a sunlit floor patch under a wall) takes more than one compensation
  // ray: a render resumed at iteration 3 chooses the same and is the same bit for bit.
  std::string sunArgs = withoutRenderBlock(dir, "sunpatch", "sunpatch", {"sunpatch.obj", "sunpatch.mtl"});
  auto sunFull = test::runPlc(sunArgs + " --iterations 5 --stats -o " + dir.file("sun_full.pfm"));
  ASSERT_EQ(sunFull.exitCode, 0) << sunFull.err;
  const int sunKc = nlohmann::json::parse(sunFull.out).at("compensation_samples_chosen").get<int>();
  EXPECT_GE(sunKc, 2);
  ASSERT_EQ(test::runPlc(sunArgs + " --iterations 3 --checkpoint " + dir.file("sun.ckpt") + " -o " + dir.file("sun_part.pfm")).exitCode, 0);
  auto sunResumed = test::runPlc("render --resume " + dir.file("sun.ckpt") + " --iterations 5 --stats -o " + dir.file("sun_resumed.pfm"));
  ASSERT_EQ(sunResumed.exitCode, 0) << sunResumed.err;
  EXPECT_EQ(nlohmann::json::parse(sunResumed.out).at("compensation_samples_chosen"), sunKc);
  EXPECT_EQ(test::readFile(dir.file("sun_full.pfm")), test::readFile(dir.file("sun_resumed.pfm")));
  // Where nothing is chosen (--no-adaptive), the render is the one --spp 8 gives: the same VPLs
  // for a memory budget, no auto-spp in its checkpoint, and --spp 8 accepted on resume.
  std::string fixed = args + " --no-adaptive --memory-budget 3M --iterations 3 --stats";
  auto a = test::runPlc(fixed + " --checkpoint " + dir.file("f.ckpt") + " -o " + dir.file("f.pfm"));
  auto b = test::runPlc(fixed + " --spp 8 -o " + dir.file("g.pfm"));
  ASSERT_EQ(a.exitCode, 0) << a.err;
  ASSERT_EQ(b.exitCode, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(a.out).at("vpls"), nlohmann::json::parse(b.out).at("vpls"));
  EXPECT_EQ(test::readFile(dir.file("f.pfm")), test::readFile(dir.file("g.pfm")));
  EXPECT_EQ(readCheckpoint(dir.file("f.ckpt")).options.at("image").at("auto-spp"), false);
  EXPECT_EQ(test::runPlc("render --resume " + dir.file("f.ckpt") + " --iterations 4 --spp 8 -o " + dir.file("h.pfm")).exitCode, 0);
}

// A path-traced render resumes (the VPL integrators' compensation, on by default, is not
// the path tracer's).
TEST(Interrupt, APathTracedRenderResumes) {
  TempDir dir;
  std::string args = "render " + kScene + " --integrator path --spp 2 --width 16 --height 16 --seed 3 -q";
  ASSERT_EQ(test::runPlc(args + " --iterations 4 -o " + dir.file("full.pfm")).exitCode, 0);
  ASSERT_EQ(test::runPlc(args + " --iterations 2 --checkpoint " + dir.file("p.ckpt") + " -o " + dir.file("part.pfm")).exitCode, 0);
  auto resumed = test::runPlc("render --resume " + dir.file("p.ckpt") + " --iterations 4 -o " + dir.file("resumed.pfm"));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  EXPECT_EQ(test::readFile(dir.file("full.pfm")), test::readFile(dir.file("resumed.pfm")));
}

TEST(Interrupt, ResumeRefusesAChangedSceneOrIncompatibleOptions) {
  TempDir dir;
  for (const char* f : {"furnace.json", "furnace.obj", "furnace.mtl"})
    std::filesystem::copy(test::sourcePath(std::string("scenes/furnace/") + f), dir.file(f));
  std::string args = "render " + dir.file("furnace.json") +
                     " --integrator lightcuts --vpls 1000 --spp 1 --iterations 2 -q -o " + dir.file("a.exr") +
                     " --checkpoint " + dir.file("a.ckpt");
  ASSERT_EQ(test::runPlc(args).exitCode, 0);
  auto spp = test::runPlc("render --resume " + dir.file("a.ckpt") + " --iterations 3 --spp 4");
  EXPECT_EQ(spp.exitCode, 2);
  EXPECT_NE(spp.err.find("incompatible"), std::string::npos) << spp.err;
  // A checkpoint from before --sampled-reps (no such key) rendered without it: turning it on
  // when resuming would mix two estimators in one image.
  Checkpoint old = readCheckpoint(dir.file("a.ckpt"));
  ASSERT_TRUE(old.options.at("image").contains("sampled-reps"));
  old.options["image"].erase("sampled-reps");
  writeCheckpoint(dir.file("old.ckpt"), old);
  for (const char* ck : {"a.ckpt", "old.ckpt"}) {
    auto reps = test::runPlc("render --resume " + dir.file(ck) + " --iterations 3 --sampled-reps");
    EXPECT_EQ(reps.exitCode, 2) << ck;
    EXPECT_NE(reps.err.find("--sampled-reps true is incompatible with the checkpoint (false)"), std::string::npos)
        << reps.err;
  }
  test::writeFile(dir.file("furnace.mtl"), "newmtl wall\nKd 0.6 0.6 0.6\nKe 1 1 1\n");
  auto changed = test::runPlc("render --resume " + dir.file("a.ckpt") + " --iterations 3");
  EXPECT_EQ(changed.exitCode, 2);
  EXPECT_NE(changed.err.find("scene files changed"), std::string::npos) << changed.err;
  test::writeFile(dir.file("junk.ckpt"), "PLCCKPT1 but not really");
  auto junk = test::runPlc("render --resume " + dir.file("junk.ckpt"));
  EXPECT_EQ(junk.exitCode, 2);
  EXPECT_NE(junk.err.find("junk.ckpt"), std::string::npos) << junk.err;
}

}  // namespace
}  // namespace plc
