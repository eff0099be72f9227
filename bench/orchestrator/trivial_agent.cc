// A protocol-v1 agent that measures nothing: the baseline for orchestration overhead.
#include <cstdio>

int main() {
  std::fputs(
      "{\"protocol\": 1, \"agent\": {\"name\": \"toy\", \"version\": \"1\"},\n"
      " \"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], \"y\": [1.0, 2.5]}},\n"
      " \"checks\": []}\n",
      stdout);
  return 0;
}
