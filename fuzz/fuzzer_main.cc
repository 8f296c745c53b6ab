// The libFuzzer entry point of one target, named by FCGRASP_FUZZ_TARGET (fuzz/CMakeLists.txt
// compiles this file once per fuzzer).
#include <cstddef>
#include <cstdint>

#include "targets.h"

#define FCGRASP_STRINGIFY2(x) #x
#define FCGRASP_STRINGIFY(x) FCGRASP_STRINGIFY2(x)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fcgrasp::fuzz::RunTarget(FCGRASP_STRINGIFY(FCGRASP_FUZZ_TARGET), data, size);
}
