// `glassfuse info PATH`: what a ROS bag (.bag, .db3, .mcap, a rosbag2 folder), a dataset folder or
// a result folder holds, without importing or processing it (src/info).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "glassfuse/info/recording_info.hpp"
#include "glassfuse/io/dataset.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

namespace {

void print_folder(const std::string& path, info::Kind kind) {
  if (kind == info::Kind::dataset) std::cout << info::dataset_text(info::summarize_dataset(path));
  if (kind == info::Kind::result) std::cout << info::result_text(info::summarize_result(path));
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "info", "What a ROS bag (.bag, .db3, .mcap), a dataset or a result folder holds: topics, counts, span, camera, truth");
  cmd->add_option("path", *path, "A ROS 1 .bag, rosbag2 .db3 or folder, .mcap, dataset folder or result folder")->required();
  cmd->callback([path] {
    namespace fs = std::filesystem;
    switch (info::kind_of(*path)) {
      case info::Kind::bag: {
        ProgressBar bar("info", "");  // read by bytes
        const auto summary = info::summarize_bag(*path, [&bar](double f) { bar.fraction(f); });
        bar.finish();
        std::cout << info::bag_text(summary);
        return;
      }
      case info::Kind::dataset:
      case info::Kind::result: print_folder(*path, info::kind_of(*path)); return;
      case info::Kind::parent: {
        // A folder of folders (results/demo: dataset/ and result/ side by side): each in turn.
        bool first = true;
        std::vector<fs::path> children;
        for (const auto& entry : fs::directory_iterator(*path)) children.push_back(entry.path());
        std::sort(children.begin(), children.end());
        for (const auto& child : children) {
          const auto kind = info::kind_of(child.string());
          if (kind != info::Kind::dataset && kind != info::Kind::result) continue;
          if (!first) std::cout << "\n";
          first = false;
          print_folder(child.string(), kind);
        }
        return;
      }
      case info::Kind::unknown: break;
    }
    std::cerr << "glassfuse info: " << *path
              << ": not a ROS bag (.bag, .db3, .mcap, rosbag2 folder), a dataset folder (dataset.yaml) or a result folder "
                 "(frames.csv with fused and mask)\n";
    throw CLI::RuntimeError(1);
  });
}

}  // namespace glassfuse::cli
