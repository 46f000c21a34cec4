sl_add_module(
  NAME core
  SOURCES atomic_file.cc check.cc csv.cc digest.cc error.cc json.cc logging.cc parallel.cc progress.cc timer.cc
  DEPS fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS PkgConfig::XXHASH
  TESTS atomic_file_test.cc check_test.cc csv_test.cc digest_test.cc json_test.cc parallel_test.cc progress_test.cc
)
