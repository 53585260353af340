// fsw command-line tool (placeholder until the CLI lands in this session).
#include <cstdio>
int main() {
    std::fprintf(stderr, "fsw: not yet\n");
    return 2;
}
