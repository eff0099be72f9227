// A hostile agent that allocates and touches 2 GiB, then reports: under the memory
// limit the allocation fails and it dies (the job's ERROR).
#include <cstdio>
#include <cstdlib>

int main() {
  const std::size_t size = std::size_t{2} << 30;
  // volatile: the compiler may not drop an allocation whose bytes are all read back.
  volatile char* block = static_cast<volatile char*>(std::malloc(size));
  if (block == nullptr) {
    std::fprintf(stderr, "memory_hog: malloc of %zu bytes refused\n", size);
    return 1;
  }
  for (std::size_t i = 0; i < size; i += 4096) block[i] = 1;
  std::size_t touched = 0;
  for (std::size_t i = 0; i < size; i += 4096) touched += block[i];
  std::printf(
      "{\"protocol\": 1, \"agent\": {\"name\": \"memory-hog\", \"version\": \"1\"}, "
      "\"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], \"y\": [1, 3]}}, "
      "\"checks\": [], \"notes\": {\"found\": [\"touched %zu pages\"]}}\n",
      touched);
  return 0;
}
