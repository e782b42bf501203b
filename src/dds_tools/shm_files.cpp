#include "glassfuse/dds_tools/shm_files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

namespace glassfuse::dds_tools {
namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// A non-empty stem followed by `suffix`.
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool strip_suffix(std::string& s, const std::string& suffix) {
  if (!ends_with(s, suffix)) return false;
  s.resize(s.size() - suffix.size());
  return true;
}

bool all_digits(const char* s) {
  if (*s == '\0') return false;
  for (; *s; ++s) {
    if (*s < '0' || *s > '9') return false;
  }
  return true;
}

using FileKey = std::pair<uint64_t, uint64_t>;  // (device, inode)

FileKey key_of(const struct stat& st) { return {static_cast<uint64_t>(st.st_dev), static_cast<uint64_t>(st.st_ino)}; }

enum class Read { ok, gone, denied };

// errno after a failed open or read of a process's entry: a process that exited is gone, not
// unknown; anything else (EACCES, EPERM, ...) means we cannot tell what it uses.
Read failure() { return errno == ENOENT || errno == ESRCH ? Read::gone : Read::denied; }

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};

// The (device, inode) of every file-backed mapping: "start-end perms offset MAJ:MIN inode path".
Read read_maps(const std::string& path, std::vector<FileKey>& out) {
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "re"));
  if (!file) return failure();
  char* line = nullptr;
  size_t capacity = 0;
  Read result = Read::ok;
  errno = 0;
  while (::getline(&line, &capacity, file.get()) >= 0) {
    const char* p = line;
    for (int field = 0; field < 3 && p; ++field) {
      p = std::strchr(p, ' ');
      if (p) ++p;
    }
    if (!p) continue;
    char* end = nullptr;
    const unsigned long major_id = std::strtoul(p, &end, 16);
    if (*end != ':') continue;
    const unsigned long minor_id = std::strtoul(end + 1, &end, 16);
    const unsigned long long inode = std::strtoull(end, &end, 10);
    if (inode != 0) out.emplace_back(static_cast<uint64_t>(makedev(major_id, minor_id)), inode);
  }
  if (std::ferror(file.get())) result = failure();
  std::free(line);
  return result;
}

// The (device, inode) of every open file descriptor's target.
Read read_fds(const std::string& path, std::vector<FileKey>& out) {
  DIR* dir = ::opendir(path.c_str());
  if (!dir) return failure();
  Read result = Read::ok;
  while (const dirent* entry = ::readdir(dir)) {
    if (!all_digits(entry->d_name)) continue;
    struct stat st {};
    if (::stat((path + "/" + entry->d_name).c_str(), &st) == 0) {
      out.push_back(key_of(st));
    } else if (errno != ENOENT) {  // a descriptor closed meanwhile is no use
      result = failure();
      if (result == Read::denied) break;
    }
  }
  ::closedir(dir);
  return result;
}

// Every flock and POSIX lock with its holder: "1: FLOCK  ADVISORY  WRITE 14611 00:1b:35909 0 EOF"
// ("1: -> FLOCK ..." is a process waiting for it, not holding it).
void read_locks(const std::string& path, std::map<FileKey, std::vector<int>>& out) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string number, kind, mode, access, device;
    long pid = 0;
    if (!(fields >> number >> kind) || kind == "->") continue;
    if (!(fields >> mode >> access >> pid >> device)) continue;
    unsigned major_id = 0, minor_id = 0;
    unsigned long long inode = 0;
    if (std::sscanf(device.c_str(), "%x:%x:%llu", &major_id, &minor_id, &inode) != 3) continue;
    std::vector<int>& holders = out[{static_cast<uint64_t>(makedev(major_id, minor_id)), inode}];
    if (std::find(holders.begin(), holders.end(), static_cast<int>(pid)) == holders.end()) holders.push_back(static_cast<int>(pid));
  }
}

// The flocks of a group's lock files, taken without waiting and held until the group is done.
class GroupLocks {
 public:
  GroupLocks() = default;
  GroupLocks(const GroupLocks&) = delete;
  GroupLocks& operator=(const GroupLocks&) = delete;
  ~GroupLocks() {
    for (const int fd : taken_) ::close(fd);  // closing releases the lock
  }
  // True if taken; `held` is set when another open file holds it.
  bool take(int dir_fd, const std::string& name, bool& held) {
    const int fd = ::openat(dir_fd, name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return false;  // cannot tell: not taken, not held
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      taken_.push_back(fd);
      return true;
    }
    held = held || errno == EWOULDBLOCK;
    ::close(fd);
    return false;
  }

 private:
  std::vector<int> taken_;
};

bool may_unlink(const struct stat& st) { return ::geteuid() == 0 || st.st_uid == ::geteuid(); }

bool is_lock_file(const std::string& name) { return ends_with(name, "_el") || ends_with(name, "_sl"); }

// Kernel threads map no files and their fd tables are not readable without root: skip them
// (PF_KTHREAD in the flags, field 9 of /proc/PID/stat).
bool is_kernel_thread(const std::string& pid_dir) {
  std::ifstream in(pid_dir + "/stat");
  std::string text;
  if (!std::getline(in, text)) return false;
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return false;
  const char* p = text.c_str() + close + 1;
  for (int field = 0; field < 7 && p; ++field) {  // state ppid pgrp session tty_nr tpgid flags
    p = std::strchr(p, ' ');
    if (p) ++p;
  }
  if (!p) return false;
  constexpr unsigned long kPfKthread = 0x00200000;
  return (std::strtoul(p, nullptr, 10) & kPfKthread) != 0;
}

double now_s() {
  timespec now {};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

double mtime_s(const struct stat& st) {
  return static_cast<double>(st.st_mtim.tv_sec) + 1e-9 * static_cast<double>(st.st_mtim.tv_nsec);
}

struct Found {
  ShmFile file;
  struct stat st {};
};

// A file of a group about to be removed is still the one we inspected, untouched since.
bool unchanged(int dir_fd, const Found& found) {
  struct stat now {};
  if (::fstatat(dir_fd, found.file.name.c_str(), &now, AT_SYMLINK_NOFOLLOW) != 0) return errno == ENOENT;
  return key_of(now) == key_of(found.st) && now.st_mtim.tv_sec == found.st.st_mtim.tv_sec &&
         now.st_mtim.tv_nsec == found.st.st_mtim.tv_nsec;
}

}  // namespace

bool is_fastdds_shm_name(const std::string& name) {
  return starts_with(name, "fastrtps_") || starts_with(name, "sem.fastrtps_");
}

std::string fastdds_shm_group(const std::string& name) {
  std::string key = starts_with(name, "sem.") ? name.substr(4) : name;
  if (!strip_suffix(key, "_mutex") && !strip_suffix(key, "_el")) strip_suffix(key, "_sl");
  return key;
}

ProcessFileUse scan_process_file_use(const std::string& proc_root) {
  ProcessFileUse use;
  DIR* proc = ::opendir(proc_root.c_str());
  if (!proc) throw ShmDirError(proc_root + ": " + std::strerror(errno));
  std::vector<int> pids;
  while (const dirent* entry = ::readdir(proc)) {
    if (all_digits(entry->d_name)) pids.push_back(std::atoi(entry->d_name));
  }
  ::closedir(proc);
  std::sort(pids.begin(), pids.end());
  std::vector<FileKey> keys;
  for (const int pid : pids) {
    const std::string dir = proc_root + "/" + std::to_string(pid);
    if (is_kernel_thread(dir)) continue;
    keys.clear();
    Read read = read_maps(dir + "/maps", keys);
    if (read == Read::ok) read = read_fds(dir + "/fd", keys);
    if (read == Read::gone) continue;
    if (read == Read::denied) {
      use.uninspectable.push_back(pid);
      continue;
    }
    ++use.inspected;
    for (const FileKey& key : keys) {
      std::vector<int>& users = use.users[key];
      if (users.empty() || users.back() != pid) users.push_back(pid);
    }
  }
  read_locks(proc_root + "/locks", use.lock_holders);
  return use;
}

std::string process_name(const std::string& proc_root, int pid) {
  std::ifstream in(proc_root + "/" + std::to_string(pid) + "/comm");
  std::string name;
  if (!std::getline(in, name) || name.empty()) return "?";
  return name;
}

const char* to_string(ShmGroupState state) {
  switch (state) {
    case ShmGroupState::removed: return "removed";
    case ShmGroupState::would_remove: return "would remove";
    case ShmGroupState::in_use: return "in use";
    case ShmGroupState::too_young: return "too young";
    case ShmGroupState::unknown: return "kept (processes not inspected)";
    case ShmGroupState::changed: return "kept (changed since the scan)";
    case ShmGroupState::not_ours: return "kept (another user's file)";
    case ShmGroupState::failed: return "removal failed";
  }
  return "?";
}

uint64_t ShmGroup::bytes() const {
  uint64_t total = 0;
  for (const ShmFile& f : files) total += f.bytes;
  return total;
}

ShmCleanReport clean_fastdds_shm(const ShmCleanOptions& options) {
  const int dir_fd = ::open(options.dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) throw ShmDirError(options.dir + ": " + std::strerror(errno));
  struct DirFd {
    int fd;
    ~DirFd() { ::close(fd); }
  } closer{dir_fd};
  DIR* dir = ::fdopendir(::dup(dir_fd));
  if (!dir) throw ShmDirError(options.dir + ": " + std::strerror(errno));
  std::map<std::string, std::vector<Found>> grouped;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (!is_fastdds_shm_name(name)) continue;
    Found found;
    if (::fstatat(dir_fd, name.c_str(), &found.st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(found.st.st_mode)) continue;
    found.file.name = name;
    found.file.bytes = static_cast<uint64_t>(found.st.st_size);
    grouped[fastdds_shm_group(name)].push_back(found);
  }
  ::closedir(dir);

  // Files first, processes second: a file created after the scan of processes began is young.
  const ProcessFileUse use = scan_process_file_use(options.proc_root);
  const double now = now_s();
  ShmCleanReport report;
  report.processes_inspected = use.inspected;
  report.uninspectable = use.uninspectable;
  const bool unknown = !use.uninspectable.empty() && !options.force;
  for (auto& [key, found] : grouped) {
    std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) { return a.file.name < b.file.name; });
    ShmGroup group;
    group.key = key;
    group.youngest_s = 1e300;
    std::set<int> pids;
    GroupLocks locks;
    int lock_files = 0, locks_taken = 0;
    for (Found& f : found) {
      f.file.age_s = now - mtime_s(f.st);
      group.youngest_s = std::min(group.youngest_s, f.file.age_s);
      const auto users = use.users.find(key_of(f.st));
      if (users != use.users.end()) f.file.pids = users->second;
      if (is_lock_file(f.file.name)) {
        ++lock_files;
        bool held = false;
        locks_taken += locks.take(dir_fd, f.file.name, held) ? 1 : 0;
        group.lock_held = group.lock_held || held;
        const auto holders = use.lock_holders.find(key_of(f.st));
        if (held && holders != use.lock_holders.end()) {
          for (const int pid : holders->second) {
            if (std::find(f.file.pids.begin(), f.file.pids.end(), pid) == f.file.pids.end()) f.file.pids.push_back(pid);
          }
        }
      }
      pids.insert(f.file.pids.begin(), f.file.pids.end());
    }
    group.owner_gone = lock_files > 0 && locks_taken == lock_files && pids.empty();
    for (const int pid : pids) group.users.push_back({pid, process_name(options.proc_root, pid)});
    if (!pids.empty() || group.lock_held) {
      group.state = ShmGroupState::in_use;
    } else if (group.youngest_s < options.min_age_s) {
      group.state = ShmGroupState::too_young;
    } else if (unknown && !group.owner_gone) {
      group.state = ShmGroupState::unknown;
      report.refused = true;
    } else if (!std::all_of(found.begin(), found.end(), [](const Found& f) { return may_unlink(f.st); })) {
      group.state = ShmGroupState::not_ours;
    } else if (options.dry_run) {
      group.state = ShmGroupState::would_remove;
    } else if (!std::all_of(found.begin(), found.end(), [&](const Found& f) { return unchanged(dir_fd, f); })) {
      group.state = ShmGroupState::changed;  // recreated or written meanwhile: someone is starting
    } else {
      group.state = ShmGroupState::removed;
      for (Found& f : found) {
        if (::unlinkat(dir_fd, f.file.name.c_str(), 0) == 0 || errno == ENOENT) {
          f.file.removed = true;
        } else {
          f.file.error = std::strerror(errno);
          group.state = ShmGroupState::failed;
        }
      }
    }
    for (Found& f : found) {
      report.files += 1;
      report.bytes += f.file.bytes;
      if (group.state == ShmGroupState::in_use) report.in_use_files += 1;
      if (group.state == ShmGroupState::too_young) report.too_young_files += 1;
      if (group.state != ShmGroupState::in_use && group.state != ShmGroupState::too_young &&
          group.state != ShmGroupState::changed && group.state != ShmGroupState::not_ours) {
        report.removable_files += 1;
        report.removable_bytes += f.file.bytes;
      }
      if (f.file.removed) {
        report.removed_files += 1;
        report.removed_bytes += f.file.bytes;
      }
      if (!f.file.error.empty()) report.failed_files += 1;
      group.files.push_back(std::move(f.file));
    }
    report.groups.push_back(std::move(group));
  }
  return report;
}

}  // namespace glassfuse::dds_tools
