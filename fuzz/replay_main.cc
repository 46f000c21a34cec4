// Replays a fuzz campaign's logged inputs (fuzz_util.h's LogInput: SL_FUZZ_LOG) through one
// target's LLVMFuzzerTestOneInput, in order and in one process, as the campaign ran them:
// built without sanitizers (SL_FUZZ_REPLAY) to run under valgrind, whose reports name the
// input on the line before ("input N"). Usage: <target>_replay LOG [FIRST [END]] replays
// inputs FIRST <= N < END.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s LOG [FIRST [END]]\n", argv[0]);
    return 2;
  }
  FILE* log = std::fopen(argv[1], "rb");
  if (log == nullptr) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 2;
  }
  const long first = argc > 2 ? std::atol(argv[2]) : 0;
  const long end = argc > 3 ? std::atol(argv[3]) : -1;
  std::vector<uint8_t> input;
  long n = 0;
  for (unsigned char head[4]; std::fread(head, 1, 4, log) == 4; ++n) {
    const size_t size = size_t(head[0]) | size_t(head[1]) << 8 | size_t(head[2]) << 16 | size_t(head[3]) << 24;
    input.resize(size);
    if (std::fread(input.data(), 1, size, log) != size) {
      std::fprintf(stderr, "%s: input %ld is cut short (the campaign stopped while writing it)\n", argv[1], n);
      break;
    }
    if (n < first || (end >= 0 && n >= end)) continue;
    std::fprintf(stderr, "input %ld\n", n);
    try {
      LLVMFuzzerTestOneInput(input.data(), input.size());
    } catch (const std::exception& e) {  // libFuzzer would report it as a crash
      std::fprintf(stderr, "input %ld threw: %s\n", n, e.what());
    }
  }
  std::fclose(log);
  std::fprintf(stderr, "replayed inputs %ld to %ld of %ld\n", first, end >= 0 && end < n ? end : n, n);
  return 0;
}
