#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/error_of.h"
#include "common/temp_dir.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/write_signals.h"

using namespace listereo;
using namespace listereo::util;
namespace fs = std::filesystem;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& path, const std::string& content) { std::ofstream(path, std::ios::binary) << content; }

// The pid of a process that has exited and been reaped (so no process has it, barring reuse).
pid_t deadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

std::string tmpOf(const std::string& target, pid_t pid) { return target + ".tmp." + std::to_string(pid); }

}  // namespace

TEST(AtomicFile, WritesAndReplaces) {
  test::TempDir dir;
  const std::string path = dir / "out.bin";
  writeFileAtomically(path, std::string("first"));
  writeFileAtomically(path, std::string("second"));
  EXPECT_EQ(readAll(path), "second");
  EXPECT_FALSE(fs::exists(temporaryPathOf(path)));
}

// A symlink planted at the temporary's name (it is predictable) is neither followed nor removed: the
// write is refused with an error naming it, the link's target keeps its content.
TEST(AtomicFile, APlantedSymlinkAtTheTemporaryIsNotFollowed) {
  test::TempDir dir;
  const std::string victim = dir / "victim.txt", path = dir / "checkpoint.pt";
  writeAll(victim, "precious");
  fs::create_symlink(victim, temporaryPathOf(path));
  const std::string msg = test::errorOf([&] { writeFileAtomically(path, std::string("payload")); });
  EXPECT_NE(msg.find("cannot create " + temporaryPathOf(path) + ": File exists"), std::string::npos) << msg;
  EXPECT_EQ(readAll(victim), "precious");
  EXPECT_TRUE(fs::is_symlink(temporaryPathOf(path)));
  EXPECT_FALSE(fs::exists(path));
}

// Policy: a target that is itself a symlink is replaced by the rename; what it pointed to is untouched.
TEST(AtomicFile, ATargetThatIsASymlinkIsReplacedNotWrittenThrough) {
  test::TempDir dir;
  const std::string victim = dir / "victim.txt", path = dir / "train_config.yaml";
  writeAll(victim, "precious");
  fs::create_symlink(victim, path);
  writeFileAtomically(path, std::string("new"));
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_EQ(readAll(path), "new");
  EXPECT_EQ(readAll(victim), "precious");
}

TEST(AtomicFile, AFailedWriteLeavesNoTemporaryAndTheTargetIntact) {
  test::TempDir dir;
  const std::string path = dir / "log.csv";
  writeAll(path, "old");
  {
    AtomicFile f(path);
    f.write(std::string("half"));
    EXPECT_TRUE(fs::exists(f.temporaryPath()));
  }  // not committed
  EXPECT_EQ(readAll(path), "old");
  EXPECT_FALSE(fs::exists(temporaryPathOf(path)));
  const std::string msg = test::errorOf([&] { writeFileAtomically(dir / "missing/x.pt", std::string("x")); });
  EXPECT_NE(msg.find("cannot create " + (dir / "missing/x.pt.tmp.")), std::string::npos) << msg;
}

// Temporaries left by kill -9 pile up no more: the next write of the target removes those of dead
// processes (a file, or a folder of AtomicFileByName) and of an earlier process with our own pid, and
// keeps a live process's, a symlink, a folder with other content and other names.
TEST(AtomicFile, StaleTemporariesOfDeadProcessesAreRemovedOthersKept) {
  test::TempDir dir;
  const std::string path = dir / "checkpoint.pt", victim = dir / "victim.txt";
  writeAll(victim, "precious");
  const pid_t dead = deadPid(), dead2 = deadPid(), dead3 = deadPid(), dead4 = deadPid();
  writeAll(tmpOf(path, dead), "truncated");
  fs::create_directories(tmpOf(path, dead2));
  writeAll(tmpOf(path, dead2) + "/checkpoint.pt", "partial bag");
  fs::create_symlink(victim, tmpOf(path, dead3));
  fs::create_directories(tmpOf(path, dead4));
  writeAll(tmpOf(path, dead4) + "/x", "not what a writer puts there");
  const std::string live = tmpOf(path, 1), other = path + ".tmp.12x", own_earlier = tmpOf(dir / "log.csv", ::getpid());
  writeAll(live, "pid 1 is alive");
  writeAll(other, "not a temporary");
  writeAll(own_earlier, "an earlier process with our pid");

  writeFileAtomically(path, std::string("new"));
  EXPECT_FALSE(fs::exists(tmpOf(path, dead)));
  EXPECT_FALSE(fs::exists(tmpOf(path, dead2)));
  EXPECT_TRUE(fs::is_symlink(tmpOf(path, dead3)));
  EXPECT_TRUE(fs::exists(tmpOf(path, dead4) + "/x"));
  EXPECT_EQ(readAll(victim), "precious");
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(own_earlier)) << "another target's temporaries are left to its own writes";
  EXPECT_EQ(removeStaleTemporaries(dir / "log.csv"), 1);
  EXPECT_FALSE(fs::exists(own_earlier));
  EXPECT_EQ(readAll(path), "new");
}

TEST(AtomicFile, TheTemporaryOfAWriteInFlightIsNotStale) {
  test::TempDir dir;
  const std::string path = dir / "a.pt";
  AtomicFile f(path);
  EXPECT_EQ(removeStaleTemporaries(path), 0);
  EXPECT_TRUE(fs::exists(f.temporaryPath()));
}

TEST(AtomicFileByName, WritesThroughAPrivateFolderAndRefusesAPlantedOne) {
  test::TempDir dir;
  const std::string path = dir / "out.bag";
  {
    AtomicFileByName f(path);
    EXPECT_EQ(fs::status(fs::path(f.path()).parent_path()).permissions() & fs::perms::all, fs::perms::owner_all);
    writeAll(f.path(), "bag");
    f.commit();
  }
  EXPECT_EQ(readAll(path), "bag");
  EXPECT_FALSE(fs::exists(temporaryPathOf(path)));
  { AtomicFileByName uncommitted(path); writeAll(uncommitted.path(), "half"); }
  EXPECT_FALSE(fs::exists(temporaryPathOf(path)));
  EXPECT_EQ(readAll(path), "bag");

  fs::create_symlink(dir.path(), temporaryPathOf(path));  // a link to a folder: the bag would land there
  const std::string msg = test::errorOf([&] { AtomicFileByName f(path); });
  EXPECT_NE(msg.find("cannot create the folder " + temporaryPathOf(path)), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_symlink(temporaryPathOf(path)));
}

TEST(AtomicFile, AnUnwritableOutputIsFoundByTheProbe) {
  test::TempDir dir;
  const pid_t dead = deadPid();
  writeAll(tmpOf(dir / "out.pt", dead), "left by kill -9");
  EXPECT_NO_THROW(requireWritable(dir / "out.pt", "output"));
  EXPECT_TRUE(fs::is_empty(dir.path())) << "the probe is removed, and the stale temporary with it";
  std::string msg = test::errorOf([&] { requireWritable(dir / "missing/out.pt", "output"); });
  EXPECT_NE(msg.find("output " + (dir / "missing/out.pt") + " cannot be written: its folder " + (dir / "missing") +
                     ": No such file or directory"),
            std::string::npos)
      << msg;
  writeAll(dir / "file", "");
  msg = test::errorOf([&] { requireWritable(dir / "file/out.pt", "output"); });
  EXPECT_NE(msg.find("is not a folder"), std::string::npos) << msg;
  // Root ignores mode bits; sysfs refuses new files to root as well.
  const std::string read_only = ::geteuid() == 0 ? "/sys" : dir / "ro";
  if (::geteuid() != 0) {
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
  }
  msg = test::errorOf([&] { requireWritable(read_only + "/out.pt", "output"); });
  EXPECT_NE(msg.find("output " + read_only + "/out.pt cannot be written: cannot write"), std::string::npos) << msg;
}

// In a child, without any SIG_IGN of its own: a write past RLIMIT_FSIZE is EFBIG, reported like a full
// disk, instead of SIGXFSZ killing the process with the temporary left behind.
TEST(WriteSignals, AFileSizeLimitIsAWriteErrorNotADeath) {
  test::TempDir dir;
  const std::string path = dir / "big.bin";
  writeAll(path, "old");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ignoreWriteSignals();
    const rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const std::string msg = test::errorOf([&] { writeFileAtomically(path, std::string(1 << 16, 'x')); });
    ::_exit(msg.find("File too large; " + path + " is unchanged") != std::string::npos ? 0 : 3);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(readAll(path), "old");
  EXPECT_FALSE(fs::exists(tmpOf(path, pid)));
}
