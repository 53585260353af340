// fsw-bench (placeholder until the benchmarks land in this session).
#include <cstdio>
int main() {
    std::fprintf(stderr, "fsw-bench: not yet\n");
    return 2;
}
