// db_index_driver DB DELAY_MS FILE...: index FILEs into DB with the options
// of the tests, sleeping DELAY_MS after each commit so that a test can kill it
// mid-run. Exit 0 on success, 1 if a file failed, 2 on error.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "db/database.h"
#include "db/index.h"

int main(int argc, char** argv) {
  using namespace topomatch;
  if (argc < 3) {
    std::fprintf(stderr, "usage: db_index_driver DB DELAY_MS FILE...\n");
    return 2;
  }
  try {
    IndexOptions options;
    options.d2.pairs = 1u << 14;  // the options of tests/db/test_index.cpp
    options.pipeline.resample_factor = 1.0;
    std::vector<std::filesystem::path> inputs(argv + 3, argv + argc);
    auto files = collect_model_files(inputs);
    Database db = Database::open_for_writing(argv[1], database_params(options), false);
    int delay = std::atoi(argv[2]);
    IndexSummary s = index_files(db, files, options, [&](std::size_t, std::size_t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay));
    });
    std::printf("indexed %zu skipped %zu failed %zu\n", s.indexed, s.skipped, s.failed);
    return s.failed > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "db_index_driver: %s\n", e.what());
    return 2;
  }
}
