// Shared by the mlsls-bench cases: strict parsing of option values ("1,2,4"; "0.5"), a PETSc
// options database pushed for the length of one run, and output from rank 0 only.
#pragma once

#include <mpi.h>
#include <petscsys.h>

#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"

namespace mlsls::bench {

// A comma-separated list of T, every item wholly a T; false when empty or malformed.
template <typename T>
bool parse_list(const std::string& text, std::vector<T>& values) {
  values.clear();
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::stringstream field(item);
    T value;
    if (!(field >> value) || !field.eof()) return false;
    values.push_back(value);
  }
  return !values.empty();
}

template <typename T>
bool parse_value(const std::string& text, T& value) {
  std::stringstream field(text);
  return static_cast<bool>(field >> value) && field.eof();
}

// Walks the "-key value" pairs of a case's arguments: handle(key, value, ok) returns false for
// an unknown key and clears `ok` for a bad value. False, with `error` set, at the first
// malformed pair, unknown key or bad value.
template <typename Handle>
bool parse_key_values(int argc, const char* const* argv, std::string& error, Handle handle) {
  for (int i = 0; i < argc; ++i) {
    std::string key = argv[i];
    if (key.size() < 2 || key[0] != '-' || i + 1 >= argc) {
      error = "expected -key value, got '" + key + "'";
      return false;
    }
    key = key.substr(1);
    const std::string value = argv[++i];
    bool ok = true;
    if (!handle(key, value, ok)) {
      error = "unknown option -" + key;
      return false;
    }
    if (!ok) {
      error = "bad value '" + value + "' for -" + key;
      return false;
    }
  }
  return true;
}

// The keys every run-driving case takes: -inputs DIR, -output_dir DIR, -table 0|1. True when
// `key` is one of them (`ok` cleared for a bad value).
inline bool parse_shared_key(const std::string& key, const std::string& value,
                             std::string& inputs, std::string& output_dir, bool& table,
                             bool& ok) {
  if (key == "inputs") {
    inputs = value;
  } else if (key == "output_dir") {
    output_dir = value;
  } else if (key == "table") {
    int flag = 1;
    ok = parse_value(value, flag) && (flag == 0 || flag == 1);
    table = flag == 1;
  } else {
    return false;
  }
  return true;
}

// PETSc options for the length of one case, as `mlsls` reads them.
class ScopedOptions {
 public:
  explicit ScopedOptions(const std::string& options) {
    MLSLS_CALL(PetscOptionsCreate(&options_));
    MLSLS_CALL(PetscOptionsInsertString(options_, options.c_str()));
    MLSLS_CALL(PetscOptionsPush(options_));
  }
  ~ScopedOptions() {
    PetscOptionsPop();
    PetscOptionsDestroy(&options_);
  }
  ScopedOptions(const ScopedOptions&) = delete;
  ScopedOptions& operator=(const ScopedOptions&) = delete;

 private:
  PetscOptions options_ = nullptr;
};

// While a case runs, PetscPrintf to stdout (the Simulation's set-up line) goes to stderr, so
// that stdout holds the JSON lines alone.
inline PetscErrorCode (*petsc_vfprintf)(FILE*, const char[], va_list) = nullptr;
inline PetscErrorCode vfprintf_to_stderr(FILE* fd, const char format[], va_list arguments) {
  return petsc_vfprintf(fd == PETSC_STDOUT ? stderr : fd, format, arguments);
}
class StdoutToStderr {
 public:
  StdoutToStderr() {
    petsc_vfprintf = PetscVFPrintf;
    PetscVFPrintf = vfprintf_to_stderr;
  }
  ~StdoutToStderr() { PetscVFPrintf = petsc_vfprintf; }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;
};

// Writes `text` on rank 0 of PETSC_COMM_WORLD and flushes it (not through PetscFPrintf,
// which StdoutToStderr redirects).
inline void emit(std::FILE* out, const std::string& text) {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    std::fputs(text.c_str(), out);
    std::fflush(out);
  }
}

}  // namespace mlsls::bench
