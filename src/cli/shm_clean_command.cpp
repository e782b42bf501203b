// `glassfuse shm-clean [--dry-run] [--dir DIR] [--min-age S] [--force]`: remove the Fast DDS
// shared-memory files no live process uses (docs/shm.md). Exit 0 done, 1 bad input, 3 refused
// because some processes could not be inspected (without --force); 2 stays every command's usage error.
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "glassfuse/dds_tools/shm_files.hpp"

namespace glassfuse::cli {
namespace {

std::string megabytes(uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return text;
}

std::string users_text(const dds_tools::ShmGroup& group) {
  constexpr size_t kNamed = 4;
  std::string text = group.users.size() == 1 ? "in use by pid " : "in use by pids ";
  for (size_t i = 0; i < group.users.size() && i < kNamed; ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(group.users[i].pid) + " (" + group.users[i].name + ")";
  }
  if (group.users.size() > kNamed) text += " and " + std::to_string(group.users.size() - kNamed) + " more";
  return text;
}

std::string group_line(const dds_tools::ShmGroup& group, double min_age_s) {
  using State = dds_tools::ShmGroupState;
  std::string files;
  for (const auto& f : group.files) files += (files.empty() ? "" : ", ") + f.name;
  std::string state;
  char age[96];
  switch (group.state) {
    case State::in_use: state = group.users.empty() ? "in use (a process holds its lock)" : users_text(group); break;
    case State::too_young:
      std::snprintf(age, sizeof age, "too young (%.1f s old, --min-age %.1f s)", group.youngest_s, min_age_s);
      state = age;
      break;
    case State::failed:
      state = "removal failed:";
      for (const auto& f : group.files) {
        if (!f.error.empty()) state += " " + f.name + ": " + f.error + ";";
      }
      break;
    default: state = dds_tools::to_string(group.state);
  }
  return files + " (" + megabytes(group.bytes()) + "): " + state;
}

}  // namespace

void add_shm_clean_command(CLI::App& app) {
  struct Options {
    dds_tools::ShmCleanOptions clean;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "shm-clean",
      "Remove the Fast DDS shared-memory files (fastrtps_*, sem.fastrtps_* in /dev/shm) that no live process uses");
  cmd->footer(
      "Run it when creating a participant hangs (Fast DDS spins opening a shared-memory port that a dead process "
      "left), or after a process using DDS was killed with SIGKILL or by the OOM killer: such a process cannot "
      "remove its files, and they fill /dev/shm (16.8 MB a participant with glassfuse's profile).\n"
      "Files in use are never removed: a file any process maps or holds open (read from /proc/PID/maps and "
      "/proc/PID/fd) keeps its whole group (a port with its mutex and lock files, a segment with its lock). Files "
      "younger than --min-age are kept (a participant that is starting creates its files before it maps them), and "
      "so is everything but regular Fast DDS files. When some processes cannot be inspected (run it as root to see "
      "all), only groups whose every lock file it can take go (Fast DDS's owner of a segment, and the reader of a "
      "port, hold its flock while they live; a held lock keeps its group even with --force), the rest stays and it "
      "exits 3 unless --force. A group with another user's file stays. Exit 0 done, 1 bad input, 2 a usage error. "
      "See docs/shm.md.");
  cmd->add_flag("--dry-run", o->clean.dry_run, "List what would be removed; remove nothing");
  cmd->add_option("--dir", o->clean.dir, "The shared-memory directory")->capture_default_str();
  cmd->add_option("--min-age", o->clean.min_age_s, "Keep a group if any of its files changed within this many seconds")
      ->capture_default_str();
  cmd->add_flag("--force", o->clean.force,
                "Remove unused files even when some processes could not be inspected (they may be using them)");
  // For tests: the /proc to read processes from (a folder of their own).
  cmd->add_option("--proc", o->clean.proc_root, "")->group("");
  cmd->callback([o] {
    const auto& options = o->clean;
    if (!(options.min_age_s >= 0)) {
      std::cerr << "shm-clean: --min-age must be 0 or more seconds\n";
      throw CLI::RuntimeError(1);
    }
    dds_tools::ShmCleanReport report;
    try {
      report = dds_tools::clean_fastdds_shm(options);
    } catch (const dds_tools::ShmDirError& e) {
      std::cerr << "shm-clean: cannot read the directory " << e.what() << "\n";
      throw CLI::RuntimeError(1);
    }
    for (const auto& group : report.groups) std::cout << group_line(group, options.min_age_s) << "\n";
    const size_t uninspectable = report.uninspectable.size();
    size_t would_remove = 0;
    uint64_t would_remove_bytes = 0;
    for (const auto& group : report.groups) {
      if (group.state != dds_tools::ShmGroupState::would_remove) continue;
      would_remove += group.files.size();
      would_remove_bytes += group.bytes();
    }
    std::cout << (options.dry_run ? "would remove " : "removed ")
              << (options.dry_run ? would_remove : report.removed_files) << " of " << report.files
              << " Fast DDS files (" << megabytes(options.dry_run ? would_remove_bytes : report.removed_bytes) << "); "
              << report.in_use_files << " in use" << (options.dry_run ? " (dry run: nothing removed)" : "") << "\n";
    if (report.too_young_files > 0) {
      std::cout << report.too_young_files << " younger than --min-age, kept\n";
    }
    if (uninspectable > 0) {
      std::string pids;
      for (size_t i = 0; i < uninspectable && i < 8; ++i) pids += (i ? ", " : "") + std::to_string(report.uninspectable[i]);
      if (uninspectable > 8) pids += ", ...";
      std::cout << uninspectable << " of " << uninspectable + static_cast<size_t>(report.processes_inspected)
                << " processes could not be inspected (pids " << pids
                << ": their /proc/PID/maps or fd are not readable to this user)";
      if (options.force) {
        std::cout << ": --force, so files they may use were " << (options.dry_run ? "counted as removable" : "removed")
                  << "\n";
      } else {
        size_t kept = 0;
        for (const auto& group : report.groups) {
          if (group.state == dds_tools::ShmGroupState::unknown) kept += group.files.size();
        }
        std::cout << ": only groups whose lock file nobody holds " << (options.dry_run ? "would go" : "went") << "; "
                  << kept << " files kept, no lock file showing their owner gone (--force removes them)\n";
      }
    }
    if (report.failed_files > 0) {
      std::cerr << "shm-clean: " << report.failed_files << " files could not be removed\n";
      throw CLI::RuntimeError(1);
    }
    if (report.refused) throw CLI::RuntimeError(3);
  });
}

}  // namespace glassfuse::cli
