// libFuzzer harness for perigran's HDF5 readers: run.h5, ensemble.h5, sweep.h5 and checkpoint.h5.
// The input is a program of edits (h5_mutations.h) that the HDF5 library applies to a copy of a
// real file (tests/fuzz/templates/), so that the fuzzer explores damaged *contents* (missing or
// mistyped datasets and attributes, wrong shapes and lengths, absurd sizes, poisoned values), not
// the HDF5 library's own parser. Each edited file is then read as the commands read it
// (h5_readers.h); only std::runtime_error (and its kin) may come out.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "h5_readers.h"

namespace fs = std::filesystem;

namespace {
fs::path work_dir, templates;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  templates = fs::path(PERIGRAN_FUZZ_TEMPLATES);
  work_dir = fs::temp_directory_path() / ("perigran-fuzz-h5-" + std::to_string(::getpid()));
  fs::create_directories(work_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto kind = static_cast<perigran::fuzz::H5Kind>(size ? data[0] % 4 : 0);
  const fs::path file = work_dir / perigran::fuzz::kH5Templates[static_cast<int>(kind)];
  perigran::fuzz::apply_program(templates, file, data, size);
  try {
    perigran::fuzz::read_with_perigran(kind, templates, work_dir);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
