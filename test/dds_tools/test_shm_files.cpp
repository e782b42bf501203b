// The clean-up of Fast DDS's shared-memory files (dds_tools/shm_files, `glassfuse shm-clean`) on
// fake files in a folder of the test's own, never /dev/shm. What "in use" means is real: the test
// process maps or opens the files itself, and the /proc it hands over is a folder holding only a
// link to its own /proc/PID (and, where a test says so, the kernel's /proc/locks), so no other
// process on the machine changes the answer.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "glassfuse/dds_tools/shm_files.hpp"
#include "io/fresh_folder.hpp"
#include "support/child_process.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;
using dds_tools::ShmGroupState;

constexpr const char* kSegment = "fastrtps_0123456789abcdef";
constexpr const char* kSegmentLock = "fastrtps_0123456789abcdef_el";

// A file mapped into this process, the descriptor closed: only /proc/self/maps shows it.
class Mapping {
 public:
  explicit Mapping(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return;
    size_ = static_cast<size_t>(fs::file_size(path));
    void* addr = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ::close(fd);
    if (addr != MAP_FAILED) addr_ = addr;
  }
  ~Mapping() {
    if (addr_) ::munmap(addr_, size_);
  }
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  bool ok() const { return addr_ != nullptr; }

 private:
  void* addr_ = nullptr;
  size_t size_ = 0;
};

class ShmFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fresh_folder(std::string("shm_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    dir_ = root_ / "shm";
    proc_ = root_ / "proc";
    fs::create_directories(dir_);
    fs::create_directories(proc_);
    fs::create_directory_symlink("/proc/" + std::to_string(::getpid()), proc_ / std::to_string(::getpid()));
    // These tests judge "mapped" by /proc/self/maps' device and inode, which equal stat()'s on tmpfs
    // (where Fast DDS's files live) and ext4, but not on every filesystem the test folder may be on
    // (an overlayfs maps its upper file): there the premise fails, not the code.
    const fs::path probe = root_ / "probe";
    std::ofstream(probe, std::ios::binary) << std::string(4096, 'x');
    bool seen = false;
    {
      Mapping mapped(probe);
      struct stat st {};
      if (mapped.ok() && ::stat(probe.c_str(), &st) == 0) {
        const auto use = dds_tools::scan_process_file_use(proc_.string());
        seen = use.users.count({static_cast<uint64_t>(st.st_dev), static_cast<uint64_t>(st.st_ino)}) != 0;
      }
    }
    fs::remove(probe);
    if (!seen) GTEST_SKIP() << "on this filesystem /proc/self/maps does not show a mapped file's stat() device and inode";
  }

  // A file of `bytes` last modified `age_s` ago.
  fs::path make(const std::string& name, size_t bytes, double age_s = 60) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << std::string(bytes, 'x');
    set_age(path, age_s);
    return path;
  }
  static void set_age(const fs::path& path, double age_s) {
    timespec now {};
    ::clock_gettime(CLOCK_REALTIME, &now);
    const auto back = static_cast<long long>(age_s * 1e9);
    long long ns = static_cast<long long>(now.tv_sec) * 1000000000LL + now.tv_nsec - back;
    const timespec then{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
    const timespec times[2] = {then, then};
    ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0) << path;
  }

  // Two ports (each with its mutex, one with a lock file), a segment with its lock, and a file
  // that is not Fast DDS's: 7 Fast DDS files, all a minute old.
  void make_fixture() {
    make("fastrtps_port7411", 4096);
    make("fastrtps_port7411_el", 0);
    make("sem.fastrtps_port7411_mutex", 32);
    make("fastrtps_port7413", 4096);
    make("sem.fastrtps_port7413_mutex", 32);
    make(kSegment, 16384);
    make(kSegmentLock, 0);
    make("other_file", 100);
  }

  dds_tools::ShmCleanOptions options() const {
    dds_tools::ShmCleanOptions o;
    o.dir = dir_.string();
    o.proc_root = proc_.string();
    return o;
  }

  static const dds_tools::ShmGroup* group(const dds_tools::ShmCleanReport& report, const std::string& key) {
    for (const auto& g : report.groups) {
      if (g.key == key) return &g;
    }
    return nullptr;
  }

  bool exists(const std::string& name) const { return fs::exists(dir_ / name); }

  fs::path root_, dir_, proc_;
};

TEST_F(ShmFiles, NamesAndGroups) {
  EXPECT_TRUE(dds_tools::is_fastdds_shm_name("fastrtps_port7411"));
  EXPECT_TRUE(dds_tools::is_fastdds_shm_name("sem.fastrtps_port7411_mutex"));
  EXPECT_TRUE(dds_tools::is_fastdds_shm_name(kSegmentLock));
  EXPECT_FALSE(dds_tools::is_fastdds_shm_name("other_file"));
  EXPECT_FALSE(dds_tools::is_fastdds_shm_name("sem.other_mutex"));
  EXPECT_FALSE(dds_tools::is_fastdds_shm_name("xfastrtps_port1"));
  EXPECT_EQ(dds_tools::fastdds_shm_group("sem.fastrtps_port7411_mutex"), "fastrtps_port7411");
  EXPECT_EQ(dds_tools::fastdds_shm_group("fastrtps_port7411_el"), "fastrtps_port7411");
  EXPECT_EQ(dds_tools::fastdds_shm_group("fastrtps_port7411_sl"), "fastrtps_port7411");
  EXPECT_EQ(dds_tools::fastdds_shm_group("fastrtps_port7411"), "fastrtps_port7411");
  EXPECT_EQ(dds_tools::fastdds_shm_group(kSegmentLock), kSegment);
}

TEST_F(ShmFiles, UnusedGroupsGoAndAMappedPortKeepsItsWholeGroupInUseByThisProcess) {
  make_fixture();
  Mapping port(dir_ / "fastrtps_port7413");
  ASSERT_TRUE(port.ok());
  const auto report = dds_tools::clean_fastdds_shm(options());

  EXPECT_FALSE(exists("fastrtps_port7411"));
  EXPECT_FALSE(exists("fastrtps_port7411_el"));
  EXPECT_FALSE(exists("sem.fastrtps_port7411_mutex"));
  EXPECT_FALSE(exists(kSegment));
  EXPECT_FALSE(exists(kSegmentLock));
  EXPECT_TRUE(exists("fastrtps_port7413"));
  EXPECT_TRUE(exists("sem.fastrtps_port7413_mutex"));  // unmapped, but its port is in use
  EXPECT_TRUE(exists("other_file"));

  ASSERT_EQ(report.groups.size(), 3u);
  const auto* used = group(report, "fastrtps_port7413");
  ASSERT_NE(used, nullptr);
  EXPECT_EQ(used->state, ShmGroupState::in_use);
  ASSERT_EQ(used->users.size(), 1u);
  EXPECT_EQ(used->users[0].pid, ::getpid());
  EXPECT_EQ(used->users[0].name, dds_tools::process_name("/proc", ::getpid()));
  ASSERT_EQ(used->files.size(), 2u);
  EXPECT_EQ(used->files[0].name, "fastrtps_port7413");
  EXPECT_EQ(used->files[0].pids, std::vector<int>{::getpid()});
  EXPECT_EQ(used->files[0].bytes, 4096u);
  EXPECT_TRUE(used->files[1].pids.empty());
  EXPECT_EQ(group(report, "fastrtps_port7411")->state, ShmGroupState::removed);
  EXPECT_EQ(group(report, kSegment)->state, ShmGroupState::removed);
  EXPECT_EQ(group(report, "other_file"), nullptr);

  EXPECT_EQ(report.files, 7u);
  EXPECT_EQ(report.removed_files, 5u);
  EXPECT_EQ(report.removed_bytes, 4096u + 32u + 16384u);
  EXPECT_EQ(report.in_use_files, 2u);
  EXPECT_EQ(report.processes_inspected, 1);
  EXPECT_TRUE(report.uninspectable.empty());
  EXPECT_FALSE(report.refused);
}

TEST_F(ShmFiles, DryRunRemovesNothingButReportsWhatARealRunRemoves) {
  make_fixture();
  Mapping port(dir_ / "fastrtps_port7413");
  ASSERT_TRUE(port.ok());
  auto dry = options();
  dry.dry_run = true;
  const auto preview = dds_tools::clean_fastdds_shm(dry);
  for (const char* name : {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex", kSegment,
                           kSegmentLock, "fastrtps_port7413", "sem.fastrtps_port7413_mutex", "other_file"}) {
    EXPECT_TRUE(exists(name)) << name;
  }
  EXPECT_EQ(preview.removed_files, 0u);
  EXPECT_EQ(preview.removable_files, 5u);
  EXPECT_EQ(group(preview, "fastrtps_port7411")->state, ShmGroupState::would_remove);
  EXPECT_EQ(group(preview, kSegment)->state, ShmGroupState::would_remove);
  EXPECT_EQ(group(preview, "fastrtps_port7413")->state, ShmGroupState::in_use);

  const auto done = dds_tools::clean_fastdds_shm(options());
  ASSERT_EQ(done.groups.size(), preview.groups.size());
  for (size_t i = 0; i < done.groups.size(); ++i) {
    const bool previewed = preview.groups[i].state == ShmGroupState::would_remove;
    EXPECT_EQ(done.groups[i].state == ShmGroupState::removed, previewed) << done.groups[i].key;
  }
  EXPECT_EQ(done.removed_files, preview.removable_files);
  EXPECT_EQ(done.removed_bytes, preview.removable_bytes);
}

TEST_F(ShmFiles, AnOpenLockFileKeepsItsSegment) {
  make_fixture();
  const int lock = ::open((dir_ / kSegmentLock).c_str(), O_RDONLY | O_CLOEXEC);  // as Fast DDS holds its _el
  ASSERT_GE(lock, 0);
  const auto report = dds_tools::clean_fastdds_shm(options());
  ::close(lock);
  EXPECT_TRUE(exists(kSegment));
  EXPECT_TRUE(exists(kSegmentLock));
  EXPECT_EQ(group(report, kSegment)->state, ShmGroupState::in_use);
  EXPECT_EQ(group(report, kSegment)->users.at(0).pid, ::getpid());
  EXPECT_FALSE(exists("fastrtps_port7413"));
}

// glibc's sem_open creates and maps a temporary file, links it to the real name and unlinks the
// temporary: /proc/PID/maps then names "sem.XXXXXX (deleted)" with the real file's inode.
TEST_F(ShmFiles, AMutexMappedUnderItsTemporaryNameIsInUse) {
  make("fastrtps_port7415", 4096);
  const fs::path temporary = make("sem.Ab3dE9", 32);
  Mapping mutex(temporary);
  ASSERT_TRUE(mutex.ok());
  fs::create_hard_link(temporary, dir_ / "sem.fastrtps_port7415_mutex");
  fs::remove(temporary);
  std::stringstream maps;
  maps << std::ifstream("/proc/self/maps").rdbuf();
  ASSERT_NE(maps.str().find("sem.Ab3dE9 (deleted)"), std::string::npos);

  const auto report = dds_tools::clean_fastdds_shm(options());
  EXPECT_TRUE(exists("fastrtps_port7415"));
  EXPECT_TRUE(exists("sem.fastrtps_port7415_mutex"));
  ASSERT_EQ(report.groups.size(), 1u);
  EXPECT_EQ(report.groups[0].state, ShmGroupState::in_use);
  EXPECT_EQ(report.groups[0].files.at(1).pids, std::vector<int>{::getpid()});
}

TEST_F(ShmFiles, AYoungFileKeepsItsGroupUntilItIsOlderThanTheMinimumAge) {
  make("fastrtps_port7417", 4096);
  make("sem.fastrtps_port7417_mutex", 32, 0.5);
  const auto report = dds_tools::clean_fastdds_shm(options());  // min age 2 s
  EXPECT_TRUE(exists("fastrtps_port7417"));
  EXPECT_TRUE(exists("sem.fastrtps_port7417_mutex"));
  ASSERT_EQ(report.groups.size(), 1u);
  EXPECT_EQ(report.groups[0].state, ShmGroupState::too_young);
  EXPECT_NEAR(report.groups[0].youngest_s, 0.5, 0.4);
  EXPECT_EQ(report.too_young_files, 2u);

  auto younger = options();
  younger.min_age_s = 0.1;
  EXPECT_EQ(dds_tools::clean_fastdds_shm(younger).removed_files, 2u);
  EXPECT_FALSE(exists("fastrtps_port7417"));
}

TEST_F(ShmFiles, AProcessThatCannotBeInspectedStopsRemovalUnlessForced) {
  make_fixture();
  // A process whose maps cannot be read (a directory reads as EISDIR, as root too).
  fs::create_directories(proc_ / "999999" / "maps");
  const auto refused = dds_tools::clean_fastdds_shm(options());
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.uninspectable, std::vector<int>{999999});
  // Only the port without a lock file is unknown; the lock files' groups lost their owners.
  EXPECT_EQ(refused.removed_files, 5u);
  EXPECT_EQ(group(refused, "fastrtps_port7413")->state, ShmGroupState::unknown);
  EXPECT_TRUE(exists("fastrtps_port7413"));
  EXPECT_TRUE(exists("sem.fastrtps_port7413_mutex"));
  EXPECT_FALSE(exists(kSegment));
  make_fixture();  // again, for the forced run

  auto forced = options();
  forced.force = true;
  const auto report = dds_tools::clean_fastdds_shm(forced);
  EXPECT_FALSE(report.refused);
  EXPECT_EQ(report.uninspectable, std::vector<int>{999999});
  EXPECT_EQ(report.removed_files, 7u);
  EXPECT_FALSE(exists(kSegment));
  EXPECT_TRUE(exists("other_file"));
}

// /proc/locks (the real one: the kernel's every flock, whoever holds it) settles a group with a
// lock file even when a process cannot be inspected: nobody holds it, the owner is gone.
TEST_F(ShmFiles, ALockNobodyHoldsLetsItsGroupGoEvenWhenAProcessCannotBeInspected) {
  make_fixture();
  fs::create_directories(proc_ / "999999" / "maps");
  fs::create_symlink("/proc/locks", proc_ / "locks");
  const auto report = dds_tools::clean_fastdds_shm(options());
  EXPECT_TRUE(report.refused);  // the port without a lock file stays unknown
  EXPECT_EQ(group(report, kSegment)->state, ShmGroupState::removed);
  EXPECT_TRUE(group(report, kSegment)->owner_gone);
  EXPECT_EQ(group(report, "fastrtps_port7411")->state, ShmGroupState::removed);
  EXPECT_EQ(group(report, "fastrtps_port7413")->state, ShmGroupState::unknown);
  EXPECT_FALSE(group(report, "fastrtps_port7413")->owner_gone);
  EXPECT_FALSE(exists(kSegment));
  EXPECT_FALSE(exists(kSegmentLock));
  EXPECT_TRUE(exists("fastrtps_port7413"));
  EXPECT_TRUE(exists("sem.fastrtps_port7413_mutex"));
}

// A held flock keeps its group, in use by the holder, though /proc shows no process at all using
// the files (the holder is not among the processes read: another user's, say).
TEST_F(ShmFiles, AHeldLockKeepsItsGroupInUseByItsHolder) {
  make_fixture();
  fs::remove(proc_ / std::to_string(::getpid()));
  fs::create_directories(proc_ / "999999" / "maps");
  fs::create_symlink("/proc/locks", proc_ / "locks");
  const int fd = ::open((dir_ / kSegmentLock).c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  auto forced = options();
  forced.force = true;  // even forced: a held lock is a live owner
  const auto report = dds_tools::clean_fastdds_shm(forced);
  ::close(fd);
  const auto* segment = group(report, kSegment);
  ASSERT_NE(segment, nullptr);
  EXPECT_EQ(segment->state, ShmGroupState::in_use);
  ASSERT_EQ(segment->users.size(), 1u);
  EXPECT_EQ(segment->users[0].pid, ::getpid());
  EXPECT_TRUE(exists(kSegment));
  EXPECT_EQ(group(report, "fastrtps_port7411")->state, ShmGroupState::removed);
}

// Where /proc/locks does not show the holder (another PID namespace hides it), taking the lock
// still fails: the group stays, in use, though no pid can be named.
TEST_F(ShmFiles, AHeldLockKeepsItsGroupEvenWhenProcLocksDoesNotShowIt) {
  make_fixture();
  fs::remove(proc_ / std::to_string(::getpid()));
  std::ofstream(proc_ / "locks") << "";  // no lock listed at all
  const int fd = ::open((dir_ / kSegmentLock).c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  auto forced = options();
  forced.force = true;
  const auto report = dds_tools::clean_fastdds_shm(forced);
  ::close(fd);
  const auto* segment = group(report, kSegment);
  ASSERT_NE(segment, nullptr);
  EXPECT_EQ(segment->state, ShmGroupState::in_use);
  EXPECT_TRUE(segment->lock_held);
  EXPECT_TRUE(segment->users.empty());
  EXPECT_TRUE(exists(kSegment));
}

TEST_F(ShmFiles, OnlyRegularFilesAreListed) {
  fs::create_directories(dir_ / "fastrtps_port7419");
  fs::create_symlink(dir_ / "elsewhere", dir_ / "fastrtps_port7421");
  make("elsewhere", 10);
  const auto report = dds_tools::clean_fastdds_shm(options());
  EXPECT_TRUE(report.groups.empty());
  EXPECT_TRUE(fs::is_directory(dir_ / "fastrtps_port7419"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "fastrtps_port7421"));
}

TEST_F(ShmFiles, AMissingDirectoryThrows) {
  auto o = options();
  o.dir = (root_ / "missing").string();
  EXPECT_THROW(dds_tools::clean_fastdds_shm(o), dds_tools::ShmDirError);
}

// The real /proc (every process on the machine, read only): this process's mapping is found there
// too. A dry run, so whatever else runs cannot change what the test leaves.
TEST_F(ShmFiles, TheRealProcShowsThisProcessMapping) {
  make_fixture();
  Mapping port(dir_ / "fastrtps_port7413");
  ASSERT_TRUE(port.ok());
  auto o = options();
  o.proc_root = "/proc";
  o.dry_run = true;
  const auto report = dds_tools::clean_fastdds_shm(o);
  const auto* used = group(report, "fastrtps_port7413");
  ASSERT_NE(used, nullptr);
  EXPECT_EQ(used->state, ShmGroupState::in_use);
  EXPECT_EQ(used->files.at(0).pids, std::vector<int>{::getpid()});
  EXPECT_GE(report.processes_inspected, 1);
  EXPECT_TRUE(exists("fastrtps_port7411"));
}

// `glassfuse shm-clean` as a user runs it, on the same fake files.
class ShmCleanCli : public ShmFiles {
 protected:
  struct Outcome {
    int exit_code = -1;
    std::string output;
  };
  Outcome run(std::vector<std::string> args) {
    args.insert(args.begin(), {GLASSFUSE_CLI, "shm-clean"});
    ChildProcess child(std::move(args), (root_ / "cli.log").string());
    Outcome o;
    o.exit_code = child.wait_exit(std::chrono::seconds(30));
    o.output = child.output();
    return o;
  }
  std::vector<std::string> on_fixture() const { return {"--dir", dir_.string(), "--proc", proc_.string()}; }
};

TEST_F(ShmCleanCli, DryRunListsEachGroupAndRemovesNothingThenARealRunRemoves) {
  make_fixture();
  Mapping port(dir_ / "fastrtps_port7413");
  ASSERT_TRUE(port.ok());
  auto args = on_fixture();
  args.push_back("--dry-run");
  const Outcome dry = run(args);
  EXPECT_EQ(dry.exit_code, 0) << dry.output;
  const std::string pid = std::to_string(::getpid());
  EXPECT_NE(dry.output.find("fastrtps_port7413, sem.fastrtps_port7413_mutex (0.0 MB): in use by pid " + pid + " (" +
                            dds_tools::process_name("/proc", ::getpid()) + ")"),
            std::string::npos)
      << dry.output;
  EXPECT_NE(dry.output.find(std::string(kSegment) + ", " + kSegmentLock + " (0.0 MB): would remove"), std::string::npos)
      << dry.output;
  EXPECT_NE(dry.output.find("would remove 5 of 7 Fast DDS files (0.0 MB); 2 in use (dry run: nothing removed)"),
            std::string::npos)
      << dry.output;
  EXPECT_TRUE(exists(kSegment));
  EXPECT_TRUE(exists("fastrtps_port7411"));

  const Outcome done = run(on_fixture());
  EXPECT_EQ(done.exit_code, 0) << done.output;
  EXPECT_NE(done.output.find("removed 5 of 7 Fast DDS files (0.0 MB); 2 in use\n"), std::string::npos) << done.output;
  EXPECT_FALSE(exists(kSegment));
  EXPECT_TRUE(exists("fastrtps_port7413"));
  EXPECT_TRUE(exists("other_file"));
}

TEST_F(ShmCleanCli, AMissingDirectoryIsExit1WithAClearMessage) {
  const Outcome o = run({"--dir", (root_ / "missing").string(), "--dry-run"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("shm-clean: cannot read the directory " + (root_ / "missing").string() +
                          ": No such file or directory"),
            std::string::npos)
      << o.output;
}

TEST_F(ShmCleanCli, RefusesWithExit3WhenAProcessCannotBeInspectedUnlessForced) {
  make_fixture();
  fs::create_directories(proc_ / "999999" / "maps");
  const Outcome refused = run(on_fixture());
  EXPECT_EQ(refused.exit_code, 3) << refused.output;
  EXPECT_NE(refused.output.find("1 of 2 processes could not be inspected (pids 999999"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("2 files kept, no lock file showing their owner gone (--force removes them)"),
            std::string::npos)
      << refused.output;
  EXPECT_TRUE(exists("fastrtps_port7413"));
  EXPECT_FALSE(exists(kSegment));
  make_fixture();  // again, for the forced run

  auto args = on_fixture();
  args.push_back("--force");
  const Outcome forced = run(args);
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(forced.output.find("--force, so files they may use were removed"), std::string::npos) << forced.output;
  EXPECT_FALSE(exists(kSegment));
}

TEST_F(ShmCleanCli, HelpSaysWhenToRunItAndThatFilesInUseStay) {
  const Outcome o = run({"--help"});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("SIGKILL"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("hangs"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("Files in use are never removed"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("--proc"), std::string::npos) << o.output;  // a test hook, not for users
}

TEST_F(ShmCleanCli, ANegativeMinimumAgeIsExit1) {
  const Outcome o = run({"--dir", dir_.string(), "--min-age", "-1"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("--min-age must be 0 or more"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace glassfuse::test
