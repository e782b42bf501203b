#pragma once
// Fast DDS 2.9's shared-memory files and a safe clean-up of the ones no live process uses
// (docs/shm.md, `glassfuse shm-clean`). In /dev/shm the shared-memory transport keeps participant
// segments `fastrtps_<16 hex>` with a lock file `fastrtps_<hex>_el`, ports `fastrtps_port<N>` (with
// `_el`/`_sl` lock files) and their named mutexes `sem.fastrtps_port<N>_mutex`. A process killed
// with SIGKILL leaves them behind, and a later participant can spin forever opening a dead port.
//
// A file is in use when any process maps it (/proc/PID/maps, matched by device and inode: glibc's
// sem_open maps a temporary name, shown "(deleted)", that is the real file's inode) or holds it open
// (/proc/PID/fd/*). Files are removed a group at a time (a port with its mutex and locks, a segment
// with its lock) and only when no file of the group is in use and every one is older than a
// minimum age (a starting participant creates its files before it maps them). A process whose
// /proc entries cannot be read makes the answer unknown: then nothing is removed unless forced.
// Except where a lock file says more: Fast DDS's owner of a segment, and the reader of a port,
// hold an flock on its `_el` (`_sl`: readers of a shared port) for as long as they live. Each lock
// is probed as Fast DDS's own `fastdds shm clean` does, by taking it without waiting (the kernel
// answers across PID namespaces; /proc/locks, which hides holders in other namespaces, only names
// the holder). A held lock keeps its group, in use, even when forced. A group whose every lock file
// we could take lost its owner, so it goes even when some processes could not be inspected; the
// locks are held until its files are unlinked, so a participant starting meanwhile cannot take
// them and use files that are about to go. A group with a file of another user is kept (unlinking
// in the sticky /dev/shm would fail part-way and leave half a group).
// The directory and the /proc root are parameters so tests point them at their own folders.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace glassfuse::dds_tools {

// The directory to clean does not exist or cannot be listed.
struct ShmDirError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// True for a name Fast DDS's shared-memory transport creates: `fastrtps_*` or `sem.fastrtps_*`.
bool is_fastdds_shm_name(const std::string& name);
// The group a Fast DDS file belongs to: the name without `sem.` and without a `_mutex`, `_el` or
// `_sl` suffix (`sem.fastrtps_port7411_mutex` -> `fastrtps_port7411`).
std::string fastdds_shm_group(const std::string& name);

// What the processes under a /proc root map or hold open.
struct ProcessFileUse {
  std::map<std::pair<uint64_t, uint64_t>, std::vector<int>> users;  // (device, inode) -> pids
  int inspected = 0;                                                // processes read in full
  std::vector<int> uninspectable;  // pids whose maps or fd could not be read (permission)
  // From <proc_root>/locks: who holds a lock, to name them (not whether one is held: see above).
  std::map<std::pair<uint64_t, uint64_t>, std::vector<int>> lock_holders;
};
ProcessFileUse scan_process_file_use(const std::string& proc_root = "/proc");
// The pid's command name (`<proc_root>/<pid>/comm`), "?" when it cannot be read.
std::string process_name(const std::string& proc_root, int pid);

enum class ShmGroupState {
  removed,       // every file of the group is gone
  would_remove,  // dry run: it would have been removed
  in_use,        // a process maps or holds a file of the group
  too_young,     // a file of the group is younger than the minimum age
  unknown,       // unused as far as we saw, but some processes could not be inspected (no force)
  changed,       // a file was replaced or touched between the scan and the removal: kept
  not_ours,      // a file of the group belongs to another user (and we are not root): kept
  failed,        // a file could not be removed (ShmFile::error)
};
const char* to_string(ShmGroupState state);

struct ShmUser {
  int pid = 0;
  std::string name;  // from /proc/PID/comm
};

struct ShmFile {
  std::string name;
  uint64_t bytes = 0;      // st_size
  double age_s = 0;        // since the last modification
  std::vector<int> pids;   // processes that map it, hold it open or hold its flock
  bool removed = false;
  std::string error;       // why an unlink failed
};

struct ShmGroup {
  std::string key;  // fastdds_shm_group() of its files
  std::vector<ShmFile> files;
  ShmGroupState state = ShmGroupState::in_use;
  std::vector<ShmUser> users;  // every pid using a file of the group
  double youngest_s = 0;       // the youngest file's age
  bool owner_gone = false;     // it has lock files and we could take every one (docs/shm.md)
  bool lock_held = false;      // a process holds one of its lock files (users: who, if /proc/locks says)
  uint64_t bytes() const;
};

struct ShmCleanOptions {
  std::string dir = "/dev/shm";
  std::string proc_root = "/proc";
  double min_age_s = 2.0;
  bool dry_run = false;
  bool force = false;  // remove even when some processes could not be inspected
};

struct ShmCleanReport {
  std::vector<ShmGroup> groups;  // sorted by key
  size_t files = 0, removed_files = 0, in_use_files = 0, too_young_files = 0, failed_files = 0;
  size_t removable_files = 0;  // unused and old: removed, or would be by a dry run or with --force
  uint64_t bytes = 0, removed_bytes = 0, removable_bytes = 0;
  int processes_inspected = 0;
  std::vector<int> uninspectable;  // pids that could not be inspected
  bool refused = false;            // removable groups kept because of them (no force)
};

// Lists, groups and (unless dry run) removes the unused Fast DDS files in options.dir; only
// regular files. Throws ShmDirError when the directory cannot be listed.
ShmCleanReport clean_fastdds_shm(const ShmCleanOptions& options);

}  // namespace glassfuse::dds_tools
