// plc render over MPI ranks (src/dist): `mpirun -n 2 plc render` gives the image, log and
// checkpoint of a single process, bit for bit (with --mpi-batch, within double rounding); a killed rank ends the job with the last
// checkpoint and image intact, and --resume continues it with any number of ranks; an
// interrupt to mpirun saves the image and a checkpoint at once. Built when plc has MPI.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "image/image_io.h"
#include "render/checkpoint.h"
#include "test_util.h"

namespace plc {
namespace {

namespace fs = std::filesystem;

// mpirun, 2 ranks even on a machine with fewer cores, as root too (CI runs as root).
std::string mpirun(int ranks) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  return std::string(PLC_MPIEXEC) + " --oversubscribe -n " + std::to_string(ranks) + " " + PLC_BINARY;
}

int shell(const std::string& cmd) {
  int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// A small lightcuts render of the Cornell box: 48x48, 1500 VPLs, with the cut-size AOV.
std::string scene() { return test::sourcePath("scenes/cornell-box/cornell-box.json"); }
const char* kArgs = " --integrator lightcuts --vpls 1500 --width 48 --height 48 --max-cut 60 --quiet";

// Whether mpirun can start two processes here at all (a container without the shared memory
// or network Open MPI needs, say); the tests skip, saying so, when it cannot.
bool mpirunWorks() {
  static int ok = -1;
  if (ok < 0) ok = shell(mpirun(2) + " --version > /dev/null 2>&1") == 0 ? 1 : 0;
  return ok == 1;
}

#define REQUIRE_MPIRUN() \
  if (!mpirunWorks()) GTEST_SKIP() << "mpirun cannot start 2 ranks of plc here: " << mpirun(2) << " --version failed"

double maxRelativeDifference(const Image& a, const Image& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  double worst = 0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double x = a.pixels[i][c], y = b.pixels[i][c];
      double d = std::fabs(x - y) / std::max(std::fabs(y), 1e-30);
      if (x != y) worst = std::max(worst, d);
    }
  return worst;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// The log's rows without their seconds column (the only column that depends on timing).
std::string logWithoutSeconds(const std::string& path) {
  std::istringstream in(test::readFile(path));
  std::string line, out;
  while (std::getline(in, line)) {
    size_t a = line.find(','), b = line.find(',', a + 1);
    out += line.substr(0, a) + line.substr(b) + "\n";
  }
  return out;
}

TEST(Mpi, TwoRanksGiveTheSingleProcessImageBitForBit) {
  REQUIRE_MPIRUN();
  test::TempDir dir;
  std::string common = scene() + kArgs + " --iterations 8 --aov cutsize --stats";
  ASSERT_EQ(shell(std::string(PLC_BINARY) + " render " + common + " --threads 2 -o " + dir.file("one.exr") +
                  " --log " + dir.file("one.csv") + " > " + dir.file("one.json")),
            0);
  ASSERT_EQ(shell(mpirun(2) + " render " + common + " --threads 1 -o " + dir.file("two.exr") + " --log " +
                  dir.file("two.csv") + " > " + dir.file("two.json")),
            0);
  Image one = readImage(dir.file("one.exr")), two = readImage(dir.file("two.exr"));
  double rel = maxRelativeDifference(two, one);
  RecordProperty("max_relative_pixel_difference", fmt(rel));
  EXPECT_LT(rel, 1e-6);
  EXPECT_EQ(rel, 0.0) << "passes are added in index order on rank 0: the film is the same";
  EXPECT_EQ(maxRelativeDifference(readImage(dir.file("two_cutsize.exr")), readImage(dir.file("one_cutsize.exr"))), 0.0);
  EXPECT_EQ(logWithoutSeconds(dir.file("two.csv")), logWithoutSeconds(dir.file("one.csv")));
  // Both ranks rendered, 8 passes in all.
  std::string stats = test::readFile(dir.file("two.json"));
  size_t at = stats.find("\"passes_per_rank\": [");
  ASSERT_NE(at, std::string::npos) << stats;
  int a = 0, b = 0;
  ASSERT_EQ(std::sscanf(stats.c_str() + at, "\"passes_per_rank\": [%d, %d]", &a, &b), 2) << stats;
  EXPECT_EQ(a + b, 8);  // (how they split depends on timing)
  EXPECT_NE(stats.find("\"iterations\": 8"), std::string::npos) << stats;
  // --mpi-batch 3: rank 1 sends sums of up to 3 passes; the film is associated differently,
  // equal within double rounding (then the image's float rounding).
  ASSERT_EQ(shell(mpirun(2) + " render " + scene() + kArgs + " --iterations 8 --mpi-batch 3 --threads 1 -o " +
                  dir.file("batch.exr")),
            0);
  double relBatch = maxRelativeDifference(readImage(dir.file("batch.exr")), one);
  RecordProperty("max_relative_pixel_difference_mpi_batch_3", fmt(relBatch));
  EXPECT_LT(relBatch, 1e-6);
}

// The pid of rank `rank` of a job whose command line holds `marker`, or -1.
pid_t findRank(const std::string& marker, int rank) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = test::readFile(e.path().string() + "/cmdline"), env = test::readFile(e.path().string() + "/environ");
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    if (cmdline.find(marker) == std::string::npos || cmdline.find("mpirun") != std::string::npos) continue;
    std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
    for (size_t p = env.find(want); p != std::string::npos; p = env.find(want, p + 1))
      if ((p == 0 || env[p - 1] == '\0') && (p + want.size() == env.size() || env[p + want.size()] == '\0'))
        return pid_t(std::stoi(name));
  }
  return -1;
}

// A job started in the background, in its own process group (the shell execs mpirun, so
// the pid is mpirun's); whatever happens in the test, the group is killed and reaped.
class BackgroundJob {
 public:
  explicit BackgroundJob(const std::string& cmd) {
    m_pid = fork();
    if (m_pid == 0) {
      setpgid(0, 0);
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), (char*)nullptr);
      _exit(127);
    }
    if (m_pid > 0) setpgid(m_pid, m_pid);
  }
  ~BackgroundJob() {
    if (m_pid > 0 && !m_reaped) {
      kill(-m_pid, SIGKILL);
      waitpid(m_pid, nullptr, 0);
    }
  }
  pid_t pid() const { return m_pid; }
  // Waits up to `seconds` for the job to end; its wait status, or -1 on a timeout.
  int wait(double seconds) {
    auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      int status = 0;
      if (waitpid(m_pid, &status, WNOHANG) == m_pid) {
        m_reaped = true;
        return status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  pid_t m_pid = -1;
  bool m_reaped = false;
};

// Waits until the checkpoint holds at least `passes` passes (it is written atomically).
bool waitForCheckpoint(const std::string& path, int passes, double seconds) {
  auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
    if (fs::exists(path)) {
      try {
        if (readCheckpoint(path).passes >= passes) return true;
      } catch (...) {
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// kill -9 of rank 1: the job ends with an error; the checkpoint and the image on disk are
// whole; --resume continues on one process and on two ranks to the image of an
// uninterrupted single-process render.
// Without --spp anywhere, lightcuts chooses the mean count from iterations 0 and 1; a rank
// whose first pass is a later one renders both first, so every rank chooses the same count
// and the film is the single process's, bit for bit.
TEST(Mpi, TheChosenSampleCountIsEveryRanks) {
  REQUIRE_MPIRUN();
  test::TempDir dir;
  for (const char* f : {"cornell_diffuse_area.obj", "cornell_diffuse_area.mtl"})
    std::filesystem::copy(test::sourcePath(std::string("scenes/cornell-box/") + f), dir.file(f));
  nlohmann::json box = nlohmann::json::parse(test::readFile(scene()));
  box.erase("render");
  test::writeFile(dir.file("box.json"), box.dump());
  std::string common = dir.file("box.json") + kArgs + " --iterations 6 --stats";
  ASSERT_EQ(shell(std::string(PLC_BINARY) + " render " + common + " --threads 2 -o " + dir.file("one.exr") + " > " +
                  dir.file("one.json")),
            0);
  ASSERT_EQ(shell(mpirun(2) + " render " + common + " --threads 1 -o " + dir.file("two.exr") + " > " + dir.file("two.json")),
            0);
  EXPECT_EQ(maxRelativeDifference(readImage(dir.file("two.exr")), readImage(dir.file("one.exr"))), 0.0);
  nlohmann::json one = nlohmann::json::parse(test::readFile(dir.file("one.json")));
  EXPECT_GE(one.at("spp_chosen").get<int>(), 4);
  EXPECT_EQ(nlohmann::json::parse(test::readFile(dir.file("two.json"))).at("spp_chosen"), one.at("spp_chosen"));
  EXPECT_GE(one.at("compensation_samples_chosen").get<int>(), 1);  // and the compensation rays with it
  EXPECT_EQ(nlohmann::json::parse(test::readFile(dir.file("two.json"))).at("compensation_samples_chosen"),
            one.at("compensation_samples_chosen"));
}

TEST(Mpi, AKilledRankEndsTheJobAndItsCheckpointResumesOnAnyRankCount) {
  REQUIRE_MPIRUN();
  test::TempDir dir;
  std::string ck = dir.file("k.ckpt");
  std::string cmd = mpirun(2) + " render " + scene() + kArgs + " --threads 1 --iterations 100000 --write-every 1 --checkpoint " +
                    ck + " -o " + dir.file("k.exr") + " > " + dir.file("k.log") + " 2>&1";
  BackgroundJob job(cmd);
  ASSERT_GT(job.pid(), 0);
  ASSERT_TRUE(waitForCheckpoint(ck, 3, 60)) << test::readFile(dir.file("k.log"));
  pid_t victim = findRank(dir.file("k.ckpt"), 1);
  ASSERT_GT(victim, 0);
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  int status = job.wait(60);
  ASSERT_NE(status, -1) << "the job must end when a rank dies";
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the job must end with an error";
  Checkpoint c = readCheckpoint(ck);
  Image partial = readImage(dir.file("k.exr"));
  EXPECT_EQ(partial.width, 48);
  EXPECT_GE(c.passes, 3);
  RecordProperty("passes_in_checkpoint_at_kill", c.passes);
  int total = c.passes + 3;
  std::string n = " --iterations " + std::to_string(total) + " --quiet";
  ASSERT_EQ(shell(std::string(PLC_BINARY) + " render --resume " + ck + n + " -o " + dir.file("r1.exr")), 0);
  ASSERT_EQ(shell(mpirun(2) + " render --resume " + ck + n + " --threads 1 -o " + dir.file("r2.exr")), 0);
  ASSERT_EQ(shell(std::string(PLC_BINARY) + " render " + scene() + kArgs + n + " -o " + dir.file("u.exr")), 0);
  Image u = readImage(dir.file("u.exr"));
  EXPECT_EQ(maxRelativeDifference(readImage(dir.file("r1.exr")), u), 0.0);
  EXPECT_EQ(maxRelativeDifference(readImage(dir.file("r2.exr")), u), 0.0);
}

// An interrupt to mpirun reaches every rank (as SIGTERM, with SIGKILL a second later): rank 0
// saves the image and a checkpoint of a whole prefix of passes at once, and the passes in
// flight are added if there is time. Whatever mpirun allowed, the checkpoint resumes to the
// single-process image.
TEST(Mpi, AnInterruptToMpirunFinishesAndCheckpoints) {
  REQUIRE_MPIRUN();
  test::TempDir dir;
  std::string ck = dir.file("i.ckpt");
  std::string cmd = mpirun(2) + " render " + scene() + kArgs + " --threads 1 --iterations 100000 --checkpoint " + ck +
                    " --checkpoint-every 1000 --log " + dir.file("i.csv") + " -o " + dir.file("i.exr") + " > " +
                    dir.file("i.log") + " 2>&1";
  BackgroundJob job(cmd);
  ASSERT_GT(job.pid(), 0);
  // The signal once a pass is logged: the ranks are rendering, so they catch it, on a machine of
  // any speed. --checkpoint-every 1000: the first checkpoint is the interrupt's.
  auto t0 = std::chrono::steady_clock::now();
  auto logged = [&] {
    std::string text = test::readFile(dir.file("i.csv"));
    return std::count(text.begin(), text.end(), '\n') >= 2;  // the header and a pass
  };
  while (!logged() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(logged()) << test::readFile(dir.file("i.log"));
  ASSERT_EQ(kill(job.pid(), SIGINT), 0);
  ASSERT_NE(job.wait(60), -1) << "the job must end after an interrupt";
  std::string log = test::readFile(dir.file("i.log"));
  EXPECT_NE(log.find("plc: interrupted: saved "), std::string::npos) << log;
  Checkpoint c = readCheckpoint(ck);
  EXPECT_GE(c.passes, 1);
  RecordProperty("passes_at_interrupt", c.passes);
  Image partial = readImage(dir.file("i.exr"));
  EXPECT_EQ(partial.width, 48);
  std::string n = " --iterations " + std::to_string(c.passes + 2) + " --quiet";
  ASSERT_EQ(shell(std::string(PLC_BINARY) + " render --resume " + ck + n + " -o " + dir.file("r.exr")), 0);
  ASSERT_EQ(shell(std::string(PLC_BINARY) + " render " + scene() + kArgs + n + " -o " + dir.file("u.exr")), 0);
  EXPECT_EQ(maxRelativeDifference(readImage(dir.file("r.exr")), readImage(dir.file("u.exr"))), 0.0);
}

}  // namespace
}  // namespace plc
