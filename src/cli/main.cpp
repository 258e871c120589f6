// The skylantern command-line tool: placeholder until the stages land.
#include <cstdio>
int main() { std::puts("skylantern " SKY_VERSION); return 0; }
