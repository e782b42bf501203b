#pragma once
// A dataset's content id, written into every result folder `process` makes (RESULT/dataset_id),
// so a result is never scored, exported or mapped against another dataset: 64-bit FNV-1a over
// dataset.yaml, frames.csv (the index: indices, stamps, file names) and every depth PNG's bytes in
// frame order. Two simulated flights with the same stamps differ in their depth images, so in
// their ids. Not a cryptographic hash: it tells datasets apart, it does not authenticate them.
#include <string>

namespace glassfuse::io {

class Dataset;

constexpr const char* kDatasetIdFile = "dataset_id";

// 16 hex digits. Reads the files' bytes (no PNG is decoded): ~40 ms for 300 VGA frames.
std::string dataset_id(const Dataset& dataset);

// Writes RESULT/dataset_id (atomically).
void write_dataset_id(const std::string& result_dir, const std::string& id);

// The id RESULT names, or "" when it names none (a recording, or a result of an older glassfuse).
std::string read_dataset_id(const std::string& result_dir);

// Refuses (DatasetError) a result that names a dataset other than `dataset`, unless `force`
// (--force-pair). A result naming none is accepted: returns false then, true when checked.
bool check_result_pair(const Dataset& dataset, const std::string& result_dir, bool force);

}  // namespace glassfuse::io
